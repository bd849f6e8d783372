"""The one exception type a user ever sees: a mistake in their input, told in one line."""


class AquariumError(Exception):
    """A user mistake (bad file, bad argument). The CLI prints ``str(err)`` and exits 2.

    The message names the file or argument and the problem, in one line.
    """
