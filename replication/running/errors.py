"""Bad input, in one line: the exit status and message of every configuration error, Hydra's own included.

Exit status 2 is bad input (README); Hydra reports its errors over several lines and exits 1, which the
README reserves for a diverged run.  ``one_line`` turns Hydra's and OmegaConf's messages into one line,
``refuse`` prints a line and exits 2, and ``explained`` gives a key that the chosen controller or path does
not have the same message whether it was set with ``+`` or without, in a single run, a sweep's command line
(``first_job``) or one of its jobs (``job_error``).
"""

from __future__ import annotations

import re
import sys
from typing import NoReturn

from hydra.errors import HydraException, OverrideParseException
from omegaconf.errors import OmegaConfBaseException

from ..schema import ConfigError

CONFIG_ERRORS = (HydraException, OmegaConfBaseException, ConfigError)
BAD_INPUT = 2  # exit status of bad input, before any simulation


def refuse(message: str) -> NoReturn:
    """``error: <message>`` on one line of stderr, exit status 2."""
    print(f"error: {' '.join(str(message).split())}", file=sys.stderr, flush=True)
    raise SystemExit(BAD_INPUT)


def one_line(exc: BaseException) -> str:
    """The message of a configuration error on one line: Hydra's option lists joined, its config search
    path, caret lines and grammar links dropped, an OmegaConf cause's first line kept."""
    lines, options, where = [], [], None
    for raw in str(exc).splitlines():
        line = raw.strip()
        if line.startswith("Config search path"):
            break
        if not line or set(line) <= {"^"} or line.startswith("See https://"):
            continue
        if m := re.match(r"Available options in '(.*)':", line):
            where = m.group(1)
        elif where is not None and raw.startswith("\t"):
            options.append(line)
        else:
            lines.append(line)
    text = "; ".join(line.rstrip(".") for line in lines)
    if where is not None:
        text += f"; options of {where}: {', '.join(options)}"
    if isinstance(exc, OverrideParseException):
        text = f"cannot parse the command line ({text}); quote a value that holds other characters, e.g. key='value'"
    cause = exc.__cause__
    if isinstance(cause, OmegaConfBaseException) and str(cause).strip():
        text += f" ({str(cause).strip().splitlines()[0]})"
    for option, (made_by, file) in GENERATED.items():
        if f"Could not find '{option}'" in text:
            text += f"; {file} is written by `{made_by}`, and a clone has it committed: `git checkout -- {file}`"
    return text


# config options that a make target writes (the Makefile's GENERATED_CONF): a missing one says how to get it
GENERATED = {"reading/best_fit": ("make readings", "conf/reading/best_fit.yaml")}


def unknown_key(exc: BaseException) -> str | None:
    """The key of a 'not in struct' composition error (a key the composed config does not have), or None."""
    cause = exc.__cause__
    m = re.search(r"full_key: (\S+)", str(cause)) if "not in struct" in str(cause) else None
    return m.group(1) if m else None


def explained(exc: BaseException, overrides: list[str]) -> str:
    """One line for a composition error of ``overrides``; a key the config does not have gets the message
    of the parameter check (``+key=value`` composes, and the check names the keys that are allowed)."""
    from .compose import compose_all

    key = unknown_key(exc)
    if key is not None:
        from ..engine.params import RunParams

        plus = [f"+{o}" if o.split("=", 1)[0] == key else o for o in overrides]
        try:
            RunParams.from_cfg(compose_all([plus])[0])
        except ConfigError as err:
            return str(err)
        except CONFIG_ERRORS:  # the retry does not compose either: Hydra's own words
            pass
    return one_line(exc)


def first_job(overrides: list[str]) -> list[str]:
    """A sweep's command-line overrides as one job of it: each swept key at its first value, Hydra's own
    keys left out (what ``explained`` composes again to word a sweep's composition error)."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    try:
        parsed = OverridesParser.create().parse_overrides(list(overrides))
        return [
            f"{o.get_key_element()}={next(iter(o.sweep_string_iterator()))}" if o.is_sweep_override() else o.input_line
            for o in parsed
            if not o.is_hydra_override()
        ]
    except Exception:  # a glob or grammar this parser cannot expand: Hydra's own words then
        return [o for o in overrides if not o.startswith(("hydra.", "hydra/"))]


def job_error(exc: BaseException, overrides: list[str]) -> BaseException:
    """A job's composition error as the sweep records it: a key its path or controller does not have gets
    the parameter check's message (ConfigError), as with ``+key=value``; other errors unchanged."""
    if unknown_key(exc) is None:
        return exc
    return ConfigError(explained(exc, overrides))


def deleted(message: str, overrides: list[str]) -> str:
    """A resolution error caused by deleting a key that another key interpolates (``~speed``: run_name
    reads it) says so; any other message unchanged."""
    m = re.search(r"config key '([^']+)' could not be resolved: Interpolation key '([^']+)' not found", message)
    if m is None:
        return message
    key, missing = m.groups()
    gone = [d for o in overrides if o.startswith("~") and (d := o[1:].split("=", 1)[0])]
    gone = [d for d in gone if missing == d or missing.startswith(f"{d}.")]
    if not gone:
        return message
    return (
        f"~{gone[0]} deletes '{gone[0]}', which config key '{key}' interpolates ({message}): set "
        f"{gone[0]}=<value> instead of deleting it"
    )
