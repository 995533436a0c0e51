"""What every command line of meltable_post shares: an argument parser whose
errors are one line (no usage block), and a guard that turns a bad value
raised inside a tool into one line on stderr (no traceback).

    from .cliutil import ArgumentParser, guarded
    ap = ArgumentParser(prog="meltable packing", description=...)
    ...
    if __name__ == "__main__":
        guarded(main)
"""
from __future__ import annotations

import argparse
import sys

# `meltable SUB ...` names its sub-command in the messages: set by
# meltable_post.cli for the one top-level parser the tool makes next.
_prog_override: list[str] = []


class LineFormatter(argparse.HelpFormatter):
    """Descriptions and epilogs wrapped line by line: a line break in the
    text stays a line break, a long line is wrapped to the terminal."""

    def _fill_text(self, text, width, indent):
        import textwrap
        return "\n".join(textwrap.fill(line, width, initial_indent=indent, subsequent_indent=indent + "  ")
                         if line.strip() else "" for line in text.splitlines())


class ArgumentParser(argparse.ArgumentParser):
    """argparse.ArgumentParser with one-line errors:
    `PROG: error: MESSAGE (PROG --help lists the options)`, exit status 2."""

    def __init__(self, *args, **kwargs):
        if _prog_override:
            kwargs["prog"] = _prog_override.pop()
        kwargs.setdefault("formatter_class", LineFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} ({self.prog} --help lists the options)\n")


# The errors a tool raises for bad input or a missing/unreadable file; anything
# else is a bug and keeps its traceback.
USER_ERRORS = (ValueError, KeyError, OSError, RuntimeError)


def one_line(err: BaseException) -> str:
    text = err.args[0] if isinstance(err, KeyError) and err.args else str(err)
    return " ".join(str(text).split()) or type(err).__name__


def guarded(main, argv=None, prog: str | None = None) -> None:
    """Run `main(argv)`; a USER_ERRORS exception exits with one line on stderr
    (`PROG: error: ...`, status 1), Ctrl-C with status 130."""
    name = prog or (sys.argv[0] if sys.argv and sys.argv[0] else "meltable")
    try:
        main(argv)
    except KeyboardInterrupt:
        print(f"{name}: interrupted", file=sys.stderr)
        sys.exit(130)
    except BrokenPipeError:                  # output piped into e.g. head: stop quietly
        import os
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(141)
    except USER_ERRORS as err:
        msg = one_line(err)
        sys.exit(msg if msg.startswith("error:") or ": error:" in msg else f"{name}: error: {msg}")
