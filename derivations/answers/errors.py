"""The error of text outside the answer language, raised by the tokenizer and the parsers alike."""


class ParseError(ValueError):
    """The answer is not in the answer language; the message says where and what was expected."""
