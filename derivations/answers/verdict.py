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
    "undecided": ("incorrect", "Your answer could not be proved equal to the expected one, so it is not "
                               "accepted; ask your teacher to look at it."),
    "invalid": ("invalid", "The answer could not be read: {detail}."),
}


@dataclass(frozen=True)
class Verdict:
    """A checked answer; ``assert check(q, a).correct`` is the nbgrader/otter idiom, and it renders in Jupyter.

    ``exact`` is True when the verdict is certain: an exact proof or refutation, or input that was rejected;
    False when numbers decided it (a decimal answer, a numeric difference, or nothing could be proved).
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

    def __post_init__(self):
        if self.code not in CODES or CODES[self.code][0] != self.verdict:
            raise ValueError(f"verdict: code {self.code!r} does not go with verdict {self.verdict!r}")

    @classmethod
    def of(cls, code, detail="", *, exact=True, method="", answer="", latex="", notes=(), interpreted=None):
        """A Verdict for a feedback code, its sentence filled in with ``detail``."""
        verdict, sentence = CODES[code]
        feedback = sentence.format(detail=detail)
        if notes:
            feedback += " Note: " + "; ".join(notes) + "."
        return cls(verdict, code, feedback, exact, method, answer, latex, tuple(notes), interpreted)

    @property
    def correct(self):
        """True exactly when the answer was proved equal to the expected one."""
        return self.verdict == "correct"

    def __bool__(self):
        return self.correct

    def to_json(self):
        """The contract of ``derivations check --json``: verdict, code, feedback, exact."""
        return {"verdict": self.verdict, "code": self.code, "feedback": self.feedback, "exact": self.exact}

    def __str__(self):
        mark = {"correct": "✓", "incorrect": "✗", "invalid": "?"}[self.verdict]
        return f"{mark} {self.verdict} ({self.code}): {self.feedback}"

    def _repr_html_(self):
        return card(self)
