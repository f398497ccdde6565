"""A progress bar on standard error for long runs (tqdm), shown only when standard error is a terminal."""

import sys
from contextlib import contextmanager


@contextmanager
def bar(total, description):
    """A context whose value ``tick(n)`` advances a bar of ``total`` steps; silent when stderr is not a terminal."""
    from tqdm import tqdm

    with tqdm(total=total, desc=description, unit="row", file=sys.stderr, disable=None, leave=False) as shown:
        yield shown.update
