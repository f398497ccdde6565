"""Names printed to a terminal: escape sequences and invisible characters shown, printable text unchanged."""

from hypothesis import given
from hypothesis import strategies as st

from derivations.answers.printable import printable


def test_an_ansi_escape_sequence_is_shown_not_run():
    assert printable("ada\x1b[2J\x1b[31m") == "ada\\x1b[2J\\x1b[31m"


def test_invisible_and_reversing_characters_are_shown():
    assert printable("bo\u202eb\u200b\r\n\x00\ud800") == "bo\\u202eb\\u200b\\x0d\\x0a\\x00\\ud800"


@given(st.text())
def test_the_result_is_printable_and_printable_text_is_unchanged(text):
    shown = printable(text)
    assert all(c.isprintable() or c == " " for c in shown)
    if all(c.isprintable() or c == " " for c in text):
        assert shown == text


@given(st.text(st.characters(categories=["Cc", "Cf", "Cs"]), min_size=1))
def test_every_control_character_becomes_a_backslash_escape(text):
    shown = printable(text)
    assert shown.count("\\") == len(text) and not set(text) & set(shown)
