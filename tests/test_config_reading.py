"""A config file read as Snakemake reads it, every problem named (saltpipe.config.reading),
and files and --config values merged as Snakemake merges them (saltpipe.config.sources).
The expected lines are those of the texts written here; Snakemake's own parsers are the
reference for the --config values, the merge and the command line."""
from pathlib import Path

import pytest

from saltpipe.config import ConfigError, read_config_file, read_yaml
from saltpipe.config.sources import config_values, merged_config, update_config

ROOT = Path(__file__).resolve().parents[1]
CI = (ROOT / "config" / "ci.yaml").read_text()


def _problem(tmp_path, content, name="c.yaml") -> tuple[Path, str]:
    path = tmp_path / name
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    with pytest.raises(ConfigError) as err:
        read_config_file(path)
    assert "Traceback" not in str(err.value)
    return path, str(err.value)


# text, the line:column the message starts with (None: the line only), words it holds
SYNTAX = [
    ("contact:\n  k_n: 1.0e+7\n  mu: [0.5\nbed: {}\n", "4", ["flow sequence at line 3"]),
    ("contact:\n\tk_n: 1.0e+7\n", "2:1", ["'\\t'"]),
    ("contact:\n  k_n: 1.0e+7\n  mu:0.5\nbed:\n  seed: 1\n", "4", ["line 3", "':'"]),
    ("contact: {}\n---\nbed: {}\n", "2:1", ["another document"]),
    ("contact:\n  mu: *friction\n", "2:7", ["undefined alias 'friction'"]),
    ("contact:\n  k_n: 1.0e+7\n\u00a0 mu: 0.5\n", "3:1", ["non-breaking space (U+00A0)"]),
    ("contact:\n  k_n: 1.0e+7\n  \u2007mu: 0.5\n", "3:3", ["figure space"]),
    ('contact:\n  friction_bound: "positive\nbed: {}\n', "4", ["quoted scalar at line 2"]),
    ("contact:\n  k_n: 1.0e+7\n   mu: 0.5\n", "3", ["mapping values"]),
    ("contact:\n  k_n: 1\x07\n", "2:9", ["U+0007"]),
    ("cases: [{St: 100, Sh: 0.05}\n", "2", ["flow sequence at line 1"]),
]


@pytest.mark.parametrize("text,where,words", SYNTAX)
def test_a_syntax_error_names_the_file_the_line_and_the_column(tmp_path, text, where, words):
    path, message = _problem(tmp_path, text)
    assert message.startswith(f"{path}:{where}:"), message
    assert all(w in message for w in words), message
    line = int(where.split(":")[0])
    shown = text.splitlines()[line - 1].replace("\t", " ") if line <= text.count("\n") else None
    if shown is not None:            # the offending line, quoted under the message
        assert f"\n    {shown}\n" in message, message


DUPLICATES = [   # text, the key, its two lines
    (CI + "dc:\n  seed: 12\n", "dc", (CI[:CI.index("\ndc:")].count("\n") + 2, CI.count("\n") + 1)),
    ("contact:\n  mu: 0.5\n  k_n: 1.0e+7\n  mu: 0.3\n", "mu", (2, 4)),
    ("cases:\n  - St: 100\n    Sh: 0.05\n    St: 60\n", "St", (2, 4)),
    ("figures: {dpi: 100, with_dc: true, dpi: 50}\n", "dpi", (1, 1)),
    ("dc:\n  hold_ups: {1.2e-2: {}, 0.012: {}}\n", 0.012, (2, 2)),
]


@pytest.mark.parametrize("text,key,lines", DUPLICATES)
def test_a_key_given_twice_is_an_error_naming_both_lines(tmp_path, text, key, lines):
    path, message = _problem(tmp_path, text)
    assert message.startswith(f"{path}:{lines[1]}:") and f"the key {key!r} appears twice" in message
    if lines[0] != lines[1]:
        assert f"at line {lines[0]} and line {lines[1]}" in message, message
    else:
        assert f"on line {lines[0]} (columns" in message, message


def test_a_merge_key_may_still_be_overridden(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text("base: &b {mu: 0.5, k_n: 1.0e+7}\ncontact:\n  <<: *b\n  mu: 0.3\n")
    assert read_yaml(path)["contact"] == {"mu": 0.3, "k_n": 1.0e+7}


@pytest.mark.parametrize("text,start,words", [
    ("", "", ["is empty"]),
    ("# to be written\n\n", "", ["holds only comments"]),
    ("- St: 100\n- St: 60\n", ":1:1", ["the top level is a list"]),
    ("config.yaml\n", ":1:1", ["the single value 'config.yaml'"]),
    ("[1, 2]", ":1:1", ["a list"]),          # (JSON, which Snakemake tries first)
    ("# the cases\n---\n- St: 100\n", ":3:1", ["a list"]),
])
def test_an_empty_or_non_mapping_file_is_named(tmp_path, text, start, words):
    path, message = _problem(tmp_path, text)
    assert message.startswith(f"{path}{start}: ") and all(w in message for w in words), message


def test_a_byte_that_is_not_utf8_is_located(tmp_path):
    path, message = _problem(tmp_path, b"contact:\n  mu: 0.5  # caf\xe9\n")
    # line 2, and the byte after the 16 characters "  mu: 0.5  # caf"
    assert message.startswith(f"{path}:2:17: byte 0xe9 is not UTF-8"), message


def test_a_byte_order_mark_is_read_as_snakemake_reads_it(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_bytes(b"\xef\xbb\xbfcontact: {mu: 0.5}\n")
    assert read_yaml(path) == {"contact": {"mu": 0.5}}


YTE = "__use_yte__: true\nfigures:\n  with_dc: true\n  dpi: ?EXPR\n"


@pytest.mark.parametrize("expr,error", [("base_dpi * 2", "NameError"), ("100 +", "SyntaxError"),
                                        ("100 / 0", "ZeroDivisionError"),
                                        ("int('x')", "ValueError")])
def test_a_failing_yte_expression_names_its_key_and_line(tmp_path, expr, error):
    path, message = _problem(tmp_path, YTE.replace("EXPR", expr))
    assert message.startswith(f"{path}:4:") and "figures.dpi" in message and error in message


def test_yte_renders_as_in_snakemake(tmp_path):
    import yte

    text = YTE.replace("EXPR", "50 * 2") + "  ?if False:\n    main_case: {St: 1, Sh: 1}\n"
    path = tmp_path / "c.yaml"
    path.write_text(text)
    expected = yte.process_yaml(text, require_use_yte=True)
    assert read_yaml(path) == expected == {"figures": {"with_dc": True, "dpi": 100}}
    path.write_text(text.replace("true\nfig", "false\nfig", 1))   # not used: not rendered
    assert read_yaml(path)["figures"]["dpi"] == "?50 * 2"


def test_a_missing_file_or_a_directory_is_named(tmp_path):
    _, message = _problem(tmp_path, "x", name="c.yaml")   # (a scalar: to have a tmp file)
    with pytest.raises(ConfigError, match="missing.yaml: cannot be read \\(no such file\\)"):
        read_config_file(tmp_path / "missing.yaml")
    with pytest.raises(ConfigError, match="cannot be read \\(a directory"):
        read_config_file(tmp_path)


# --config: Snakemake's own parser is the reference
VALUES = ["figures={dpi: 300, with_dc: false}", "dc_check=True", "tag=1e-3", "n_x=7",
          "name='quoted'", "empty=", "cases=[{St: 100, Sh: 0.05}]", "figures={dpi: 300"]


def test_config_values_are_parsed_as_snakemake_parses_them():
    from snakemake.cli import parse_config

    assert config_values(VALUES) == parse_config(VALUES)


@pytest.mark.parametrize("entry,words", [
    ("figures.dpi=0", ["'figures.dpi'", "--config \"figures={dpi: 0}\""]),
    ("figures.main_case.St=60", ["--config \"figures={main_case: {St: 60}}\""]),
    ("dpi", ["--config dpi: not KEY=VALUE"]),
    ("1st=2", ["'1st'", "a letter or _"]),
    ("=3", ["''"]),
])
def test_a_config_entry_snakemake_refuses_is_named(entry, words):
    from snakemake.cli import parse_config

    with pytest.raises(ValueError):      # Snakemake's: a traceback on its command line
        parse_config([entry])
    with pytest.raises(ConfigError) as err:
        config_values([entry])
    assert all(w in str(err.value) for w in words), str(err.value)


def test_files_and_values_merge_as_in_snakemake(tmp_path):
    from snakemake.utils import update_config as snakemake_update

    a = {"figures": {"dpi": 100, "with_dc": True}, "cases": [{"St": 1}], "dc": {"seed": 1}}
    b = {"figures": {"dpi": 50}, "cases": [{"St": 2}], "dc": 3}
    ours, theirs = update_config(dict(a), b), dict(a)
    snakemake_update(theirs, b)
    assert ours == theirs == {"figures": {"dpi": 50, "with_dc": True}, "cases": [{"St": 2}], "dc": 3}
    (tmp_path / "a.yaml").write_text("figures: {dpi: 100, with_dc: true}\n")
    (tmp_path / "b.yaml").write_text("figures: {dpi: 50}\n")
    merged = merged_config([tmp_path / "a.yaml", tmp_path / "b.yaml"], ["figures={dpi: 70}"])
    assert merged == {"figures": {"dpi": "70", "with_dc": True}}    # (BaseLoader: a string)


def test_every_unreadable_file_is_named_not_only_the_first(tmp_path):
    (tmp_path / "b.yaml").write_text("a: 1\na: 2\n")
    with pytest.raises(ConfigError) as err:
        merged_config([tmp_path / "missing.yaml", tmp_path / "b.yaml"], ["x"])
    message = str(err.value)
    assert "missing.yaml" in message and "b.yaml:2:" in message and "--config x" in message
