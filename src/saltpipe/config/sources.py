"""The config of a run from its sources, merged as Snakemake merges them: the --configfile
files in order, then the --config KEY=VALUE values, each over what came before
(snakemake.utils.update_config: a mapping merges into a mapping, anything else replaces the
value). Each file is read by config.reading; a --config entry is parsed as Snakemake 9
parses it (snakemake.cli.parse_config), and refused, with the entry named, where Snakemake
would stop with a traceback.

Snakemake takes a --config key as a top-level key only: `figures.dpi=0` is not a nested key
but an invalid one (Snakemake 9.27: "ValueError: Invalid config definition: Config entry
must start with a valid identifier"); a nested value is given as a YAML mapping,
`figures={dpi: 300}`, which merges into the file's figures section.
"""
from __future__ import annotations

import re
from collections.abc import Mapping

import yaml

from .reading import read_config_file
from .settings import ConfigError

#: the keys Snakemake's parse_config accepts (its own pattern: two characters at least)
_KEY = re.compile(r"[a-zA-Z_][\w-]*\w$")


def update_config(config: dict, overwrite: Mapping) -> dict:
    """Merge overwrite into config in place, as snakemake.utils.update_config does."""
    for key, value in overwrite.items():
        if isinstance(value, Mapping):
            below = config.get(key)
            config[key] = update_config(below if isinstance(below, dict) else {}, value)
        else:
            config[key] = value
    return config


def _value(text: str):
    """A --config value as Snakemake reads it: int, float, True/False, else YAML with every
    scalar a string (BaseLoader), else the text itself."""
    for parse in (int, float):
        try:
            return parse(text)
        except ValueError:
            pass
    if text in ("True", "False"):
        return text == "True"
    try:
        return yaml.load(text, Loader=yaml.BaseLoader)
    except yaml.YAMLError:
        return text


def config_values(entries) -> dict:
    """The mapping of --config KEY=VALUE entries (Snakemake's parse_config); ConfigError
    naming each entry Snakemake would refuse."""
    values, problems = {}, []
    for entry in entries or ():
        key, sep, text = entry.partition("=")
        if not sep:
            problems.append(f"--config {entry}: not KEY=VALUE (e.g. --config "
                            "'figures={dpi: 300}')")
            continue
        if not _KEY.match(key):
            top, dot, rest = key.partition(".")
            if dot and _KEY.match(top):
                nested = "{" + ": {".join(rest.split(".")) + f": {text.strip(chr(39) + chr(34))}"
                nested += "}" * (rest.count(".") + 1)
                hint = (f"Snakemake takes no dotted keys: give the nested value as a mapping, "
                        f"--config \"{top}={nested}\"")
            else:
                hint = "a key is a letter or _, then letters, digits, _ or - (two characters at least)"
            problems.append(f"--config {entry}: {key!r} is not a key Snakemake accepts ({hint})")
            continue
        text = text.strip("'\"")     # (Snakemake strips quotes too)
        update_config(values, {key: None if text == "" else _value(text)})
    if problems:
        raise ConfigError("invalid --config values:\n" + "\n".join(f"  - {p}" for p in problems))
    return values


def merged_config(files, entries=()) -> dict:
    """The config Snakemake would hand the Snakefile: the files read (config.reading) and
    merged in order, then the --config entries over them. ConfigError naming every file
    (and every entry) that cannot be read, not only the first."""
    config, problems = {}, []
    for path in files:
        try:
            update_config(config, read_config_file(path))
        except ConfigError as err:
            problems.append(str(err))
    try:
        values = config_values(entries)
    except ConfigError as err:
        problems.append(str(err))
    if problems:
        raise ConfigError("\n".join(problems))
    return update_config(config, values)
