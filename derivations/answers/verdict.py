"""The outcome of checking one answer: verdict, feedback code and sentence, and how it was decided."""

from dataclasses import dataclass, field

from .card import card

VERDICTS = ("correct", "incorrect", "invalid")
CODES = {  # code: (verdict, the sentence for the student)
    "correct": ("correct", "Correct."),
    "correct_unsimplified": ("correct", "Correct, but not in simplest form: {detail}."),
    "approximate": ("incorrect", "Close, but a decimal is never exact: give the exact value (fractions, sqrt, pi)."),
    "not_normalized": ("incorrect", "Your vector points along the expected one but has the wrong length{detail}."),
    "wrong_sign": ("incorrect", "The sign is wrong: your answer is the negative of the expected one{detail}."),
    "conjugate": ("incorrect", "Check the sign in front of a square root: your answer is a conjugate of the "
                               "expected one{detail}."),
    "wrong_dimension": ("incorrect", "Wrong shape: expected {detail}."),
    "incorrect": ("incorrect", "Not correct{detail}."),
    "carried_forward": ("incorrect", "Not the expected value, but it follows correctly from your earlier answer"
                                     "{detail}: partial credit."),
    "undecided": ("incorrect", "Your answer could not be proved equal to the expected one, so it is not "
                               "accepted; ask your teacher to look at it."),
    "invalid": ("invalid", "The answer could not be read: {detail}."),
    # the steps of a working (check_working)
    "lost_root": ("incorrect", "A solution of the line before is lost{detail}."),
    "gained_root": ("incorrect", "This line gains a solution that the line before does not have{detail}."),
    "dropped_factor": ("incorrect", "A factor is lost{detail}."),
    "wrong_square": ("incorrect", "A square is expanded wrongly{detail}."),
    "assumption_not_given": ("incorrect", "This step holds only with {detail}, which is not given: state it on a line "
                                          "'assume {detail}'."),
}

SCORES = {"correct": 1.0, "correct_unsimplified": 0.75, "carried_forward": 0.5}  # every other code scores 0



def result(code, detail="", *, exact=True, method="", shown=""):
    """A result as a plain dict (code, detail, exactness, decider, the answer as LaTeX)."""
    return {"code": code, "detail": detail, "exact": exact, "method": method, "latex": shown}


@dataclass(frozen=True)
class Verdict:
    """A checked answer; ``assert check(q, a).correct`` is the nbgrader/otter idiom, and it renders in Jupyter.

    ``exact`` is True when the verdict is certain: an exact proof or refutation, or input that was rejected;
    False when numbers decided it (a decimal answer, a numeric difference, or nothing could be proved).
    ``score`` is in [0, 1]: by default 1 when correct, partial for ``correct_unsimplified`` and
    ``carried_forward`` (SCORES), 0 otherwise; nbgrader gives a cell that returns it that many points.
    """

    verdict: str
    code: str
    feedback: str
    exact: bool
    method: str = ""
    answer: str = ""
    latex: str = ""
    notes: tuple = field(default_factory=tuple)
    interpreted: object = field(default=None, repr=False)  # ``interpret.Interpreted``: text, LaTeX, MathML of the tree
    score: float = field(default=None, repr=False)  # filled in from the code by __post_init__

    def __post_init__(self):
        if self.code not in CODES or CODES[self.code][0] != self.verdict:
            raise ValueError(f"verdict: code {self.code!r} does not go with verdict {self.verdict!r}")
        score = SCORES.get(self.code, 0.0) if self.score is None else self.score
        if isinstance(score, bool) or not isinstance(score, (int, float)) or not 0 <= score <= 1:
            raise ValueError(f"score: expected a number in [0, 1], got {self.score!r}")
        object.__setattr__(self, "score", float(score))

    @classmethod
    def of(cls, code, detail="", *, exact=True, method="", answer="", latex="", notes=(), interpreted=None,
           score=None):
        """A Verdict for a feedback code, its sentence filled in with ``detail``."""
        verdict, sentence = CODES[code]
        feedback = sentence.format(detail=detail)
        if notes:
            feedback += " Note: " + "; ".join(notes) + "."
        return cls(verdict, code, feedback, exact, method, answer, latex, tuple(notes), interpreted, score)

    @property
    def correct(self):
        """True exactly when the answer was proved equal to the expected one."""
        return self.verdict == "correct"

    def __bool__(self):
        return self.correct

    def assert_correct(self):
        """Raise AssertionError with the feedback unless correct (otter-grader and nbgrader tests); else return self."""
        if not self.correct:
            raise AssertionError(self.feedback)
        return self

    def to_json(self):
        """The contract of ``derivations check --json``: verdict, code, feedback, exact."""
        return {"verdict": self.verdict, "code": self.code, "feedback": self.feedback, "exact": self.exact}

    def __str__(self):
        mark = {"correct": "✓", "incorrect": "✗", "invalid": "?"}[self.verdict]
        return f"{mark} {self.verdict} ({self.code}): {self.feedback}"

    def _repr_html_(self):
        return card(self)
