"""One line for the user when starting takes long: the first start after installing compiles
the motion's kernels (numba) while they are imported, about 15 s on two cores, once; later
starts read numba's cache in under a second."""

from __future__ import annotations

import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager

FIRST_START_MESSAGE = ("aquarium: compiling the motion's kernels (the first start after "
                       "installing; about 15 s, once)")
# Loading the cached kernels takes under a second; a start slower than this is compiling.
NOTICE_AFTER_S = 2.0


@contextmanager
def first_start_notice(after_s: float = NOTICE_AFTER_S,
                       message: str = FIRST_START_MESSAGE) -> Iterator[None]:
    """Print ``message`` to stderr if the block (the imports that compile) is still running
    after ``after_s`` seconds; nothing when it is done sooner."""
    timer = threading.Timer(after_s, lambda: print(message, file=sys.stderr, flush=True))
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
