"""The project's one configuration error, with its location as data."""

from __future__ import annotations

from os import PathLike

__all__ = ["ConfigError"]


def _one_line(text: str) -> str:
    """Escape line breaks and other unprintable characters: the message stays one line."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii")
                   for c in text)


class ConfigError(ValueError):
    """A configuration value is wrong; the message names the file (if known) and the key.

    ``str(err)`` is ``"<source>: <key>: <message>"`` (``"<key>: <message>"`` without a
    source), on one line. The three parts stay fields, so code that adds the file or a key
    prefix uses :meth:`at` / :meth:`under` instead of editing the text, and a pickle round
    trip (Dask sends errors back from workers) keeps all three.

    Parameters
    ----------
    key : str
        Dotted key of the offending entry (``gait.T_d``, ``controller.Kp[3]`` …).
    message : str
        What is wrong with it.
    source : str or path-like, optional
        The file (or other origin) the value came from.
    """

    def __init__(self, key: str, message: str, *, source: str | PathLike | None = None) -> None:
        self.key = str(key)
        self.message = str(message)
        self.source = None if source is None else str(source)
        text = f"{self.key}: {self.message}"
        if self.source is not None:
            text = f"{self.source}: {text}"
        super().__init__(_one_line(text))

    def at(self, source: str | PathLike | None) -> ConfigError:
        """The same error located in ``source`` (unchanged when ``source`` is ``None`` or
        the error already names a source)."""
        if source is None or self.source is not None:
            return self
        return ConfigError(self.key, self.message, source=source)

    def under(self, key: str, *, replace: str | None = None) -> ConfigError:
        """The same error with its key moved: ``replace`` (a key prefix) swapped for
        ``key``, or ``key`` prepended as ``key.<old key>`` when ``replace`` is ``None``."""
        if replace is not None:
            if not self.key.startswith(replace):
                return self
            new = key + self.key[len(replace):]
        else:
            new = f"{key}.{self.key}" if self.key else key
        return ConfigError(new, self.message, source=self.source)

    def __reduce__(self) -> tuple:  # picklable with its fields (Dask workers)
        return (_rebuild, (type(self), self.key, self.message, self.source))


def _rebuild(cls: type, key: str, message: str, source: str | None) -> ConfigError:
    """Unpickle a :class:`ConfigError` (or a subclass) from its fields."""
    return cls(key, message, source=source)
