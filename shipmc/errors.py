"""Errors that are the user's input, not the code's: shown as one line, exit code 2."""


class ConfigError(ValueError):
    """A config value outside its allowed range, an unreadable input file or a plug-in that does
    not meet its contract; ``str()`` is the one-line message naming the field."""
