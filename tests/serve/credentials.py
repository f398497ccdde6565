"""What the serve tests share: the teacher's token and header, and rates that never limit (tests not about rates)."""

from derivations.serve.rates import Rate, Rates

TOKEN = "teacher-token-for-tests"
TEACHER = {"Authorization": f"Bearer {TOKEN}"}
OPEN = Rates(**{name: Rate(10**6, 10**6) for name in Rates.__dataclass_fields__})
