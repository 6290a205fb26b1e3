"""The Python package against the command line: the same case gives the same numbers.

Every comparison is to what the CLI writes for the same case (summary.json, timeseries.csv,
timeseries.parquet, study.csv, --json of the calculators); the physics behind those numbers is
tested against outside references by the Rust test suite.
"""

import json
import math
import os
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import locodyn
from conftest import SHORT, SHORT_SET, run_cli


def short_case(**extra) -> locodyn.Case:
    return locodyn.Case.reference().update({**SHORT, **extra})


@pytest.fixture(scope="module")
def reference(tmp_path_factory, cli):
    """One short reference run through Python and through the CLI (CSV and Parquet)."""
    tmp = tmp_path_factory.mktemp("reference")
    result = locodyn.run(short_case())
    for fmt in ("csv", "parquet"):
        p = run_cli(
            cli, "run", "-q", "--out", str(tmp / fmt), *[f"--set={s}" for s in SHORT_SET],
            f"--set=output.time_history={fmt}", cwd=tmp,
        )
        assert p.returncode == 0, p.stderr
    return result, tmp


def without_performance(summary: dict) -> dict:
    s = dict(summary)
    s.pop("performance", None)
    return s


def test_summary_equals_the_cli_summary_json(reference):
    result, tmp = reference
    cli_summary = json.loads((tmp / "csv" / "summary.json").read_text())
    assert without_performance(result.summary) == without_performance(cli_summary)
    assert "performance" in result.summary


def test_run_warns_like_the_cli(cli, tmp_path):
    """The default pinion is outside the Sainsot fillet fit: the CLI prints one `warning:`
    line, Python issues the same text once as a ModelWarning, and summary.json lists it; the
    single wheel has no gear and no warning."""
    with pytest.warns(locodyn.ModelWarning) as caught:
        result = locodyn.run(short_case())
    notes = [str(w.message) for w in caught if issubclass(w.category, locodyn.ModelWarning)]
    assert len(notes) == 1 and "Sainsot" in notes[0]
    assert result.summary["warnings"] == notes
    p = run_cli(cli, "run", "-q", "--out", str(tmp_path / "r"),
                *[f"--set={s}" for s in SHORT_SET], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert [line[len("warning: "):] for line in p.stderr.splitlines()
            if line.startswith("warning: ")] == notes
    single = locodyn.Case.reference().update({**SHORT, "vehicle.model": "single-wheel"})
    import warnings as w
    with w.catch_warnings():
        w.simplefilter("error", locodyn.ModelWarning)
        assert locodyn.run(single).summary["warnings"] == []


def test_threads_give_the_same_numbers(reference):
    """One thread and two (the default) give the same summary bit for bit; 0 is refused."""
    result, _ = reference
    serial = locodyn.run(short_case(), threads=1)
    assert without_performance(serial.summary) == without_performance(result.summary)
    with pytest.raises(ValueError, match="threads = 0"):
        locodyn.run(short_case(), threads=0)


def test_lives_are_the_summary_lives(reference):
    result, _ = reference
    lives = result.lives
    assert set(lives) == {f"{m}-{e}" for m in range(1, 7) for e in ("de", "nde")}
    by_id = {b["id"]: b for b in result.summary["bearings"]}
    for bid, life in lives.items():
        assert life["designation"] == by_id[bid]["designation"]
        assert life["l10_lundberg_palmgren_km"] > 0 and math.isfinite(life["l10_lundberg_palmgren_km"])
    # The flat is on wheelset 1: motor 1's drive-end bearing lives shorter than motor 6's.
    assert lives["1-de"]["l10_lundberg_palmgren_km"] < lives["6-de"]["l10_lundberg_palmgren_km"]


def test_channel_equals_the_cli_csv_column_at_its_printed_precision(reference):
    result, tmp = reference
    csv = pd.read_csv(tmp / "csv" / "timeseries.csv")
    names = [c["name"] for c in result.channels()]
    assert list(csv.columns) == ["time_s", *names]
    for name in names:
        a, b = result.channel(name), csv[name].to_numpy()
        # timeseries.csv prints 8 significant digits ({:.7e}): half a unit in the last place.
        np.testing.assert_allclose(a, b, rtol=5.0001e-8, atol=1e-300, err_msg=name)
    np.testing.assert_allclose(result.time_s, csv["time_s"].to_numpy(), rtol=5.0001e-8, atol=1e-300)


def test_channel_equals_the_cli_parquet_column_exactly(reference):
    pytest.importorskip("pyarrow")
    result, tmp = reference
    pq = pd.read_parquet(tmp / "parquet" / "timeseries.parquet")
    for c in result.channels():
        assert np.array_equal(result.channel(c["name"]), pq[c["name"]].to_numpy()), c["name"]
    assert np.array_equal(result.time_s, pq["time_s"].to_numpy())


def test_channels_are_read_only_views_and_fast(reference):
    result, _ = reference
    a = result.channel("wheel_1_rail_force_n")
    assert not a.flags.writeable and a.dtype == np.float64
    assert a is result.channel("wheel_1_rail_force_n")
    with pytest.raises(KeyError, match="not recorded"):
        result.channel("gear_3_mesh_force_n")
    with pytest.raises(KeyError, match="no channel"):
        result.channel("no_such_channel")


def test_to_pandas_has_time_index_and_units(reference):
    result, _ = reference
    df = result.to_pandas()
    assert df.index.name == "time_s" and len(df) == len(result.time_s)
    assert df.attrs["units"]["wheel_1_rail_force_n"] == "N"
    assert np.array_equal(df["wheel_1_rail_force_n"].to_numpy(), result.channel("wheel_1_rail_force_n"))


def test_spectrum_equals_the_cli_spectra_csv(reference):
    result, tmp = reference
    sp = result.spectrum("wheel_1_rail_force_n")
    cli = pd.read_csv(tmp / "csv" / "spectra.csv")
    np.testing.assert_allclose(sp["frequency_hz"], cli["frequency_hz"].to_numpy(), rtol=1e-12)
    np.testing.assert_allclose(
        sp["amplitude"], cli["wheel_1_rail_force_n_amplitude"].to_numpy(), rtol=1e-7, atol=1e-300
    )


def test_write_makes_the_cli_result_folder(reference, tmp_path):
    result, tmp = reference
    out = result.write(tmp_path / "py", formats=["csv", "parquet"])
    cli_files = {p.relative_to(tmp / "csv").as_posix() for p in (tmp / "csv").rglob("*")}
    py_files = {p.relative_to(out).as_posix() for p in out.rglob("*")}
    assert cli_files | {"timeseries.parquet"} == py_files
    assert without_performance(json.loads((out / "summary.json").read_text())) == without_performance(
        result.summary
    )
    # A folder of the user's own is never replaced.
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me")
    with pytest.raises(locodyn.CaseError, match="mine"):
        result.write(mine)
    assert (mine / "notes.txt").read_text() == "keep me"


def test_case_keys_match_the_documented_table():
    keys = {k["key"]: k for k in locodyn.Case.keys()}
    assert keys["run.speed_kmh"]["unit"] == "km/h"
    assert keys["run.speed_kmh"]["default"] == "80.0"
    assert keys["defects[].length_mm"]["unit"] == "mm"
    for k in keys.values():
        assert k["doc"] and k["unit"], k


def test_case_round_trips_and_matches_init(cli, tmp_path):
    case = locodyn.Case.reference()
    case.set("run.speed_kmh", 60).set("defects.0.length_mm", 40)
    assert case["run.speed_kmh"] == 60.0 and case["defects.0.length_mm"] == 40.0
    assert locodyn.Case.from_toml(case.to_toml()) == case
    path = tmp_path / "c.toml"
    path.write_text(case.to_toml())
    assert locodyn.Case.from_toml(path) == case
    # A path given as a string is a path even when it holds an '=' (a folder per setting).
    folder = tmp_path / "speed_kmh=60"
    folder.mkdir()
    (folder / "c.toml").write_text(case.to_toml())
    assert locodyn.Case.from_toml(str(folder / "c.toml")) == case
    p = run_cli(cli, "init", cwd=tmp_path)
    assert p.returncode == 0
    assert p.stdout == locodyn.Case.reference().to_toml()
    assert locodyn.Case.healthy()["defects"] == []


def test_bad_key_and_value_raise_case_error_naming_them():
    case = locodyn.Case.reference()
    with pytest.raises(locodyn.CaseError) as e:
        case["run.sped_kmh"] = 60
    assert "sped_kmh" in str(e.value) and e.value.key == "run.sped_kmh"
    with pytest.raises(locodyn.CaseError) as e:
        case["run.speed_kmh"] = -5
    err = e.value
    assert isinstance(err, ValueError)
    assert (err.key, err.value, err.unit) == ("run.speed_kmh", "-5", "km/h")
    assert "400" in err.allowed and "km/h" in err.allowed
    assert case["run.speed_kmh"] == 80.0, "a refused value leaves the case unchanged"
    with pytest.raises(OSError):
        locodyn.Case.from_toml("no/such/file.toml")


def test_blow_up_raises_numerical_error():
    # The contact guard: a compression limit below the flat impact's stops the run.
    case = short_case(**{"numerics.max_contact_compression_m": 1.5e-4, "run.duration_s": 0.3,
                         "run.settle_time_s": 0.05})
    with pytest.raises(locodyn.NumericalError) as e:
        locodyn.run(case)
    err = e.value
    assert 0.0 < err.time_s <= 0.3
    assert "wheel" in str(err) and err.advice


def test_ctrl_c_stops_a_run_with_keyboard_interrupt():
    case = locodyn.Case.reference()  # 10 s: far longer than the interrupt delay
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        locodyn.run(case)
    timer.join()
    # Stopped long before the 10 s run could finish (the reference takes tens of seconds).
    assert time.monotonic() - started < 5.0


def test_ctrl_c_stops_a_study_with_keyboard_interrupt(tmp_path):
    """The paper study (10 cases of 10 s, about 45 s on 2 cores) stopped 1 s in raises
    KeyboardInterrupt with most cases not run: no table, no case marked failed (stopped cases
    are not failures), and `resume=True` would run the rest."""
    out = tmp_path / "paper"
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        locodyn.study("paper", jobs=2, out=out)
    timer.join()
    assert not (out / "study.csv").exists()
    assert not list(out.glob("cases/*/error.txt"))
    assert len(list(out.glob("cases/*/summary.json"))) < 10


def test_progress_callable_sees_the_fraction_grow():
    seen = []
    locodyn.run(short_case(**{"run.duration_s": 0.5, "run.settle_time_s": 0.1}), progress=seen.append)
    assert seen and seen[-1] == 1.0 and seen == sorted(seen)


STUDY = """
name = "py-speed"
[[sweep]]
label = "speed"
grid."run.speed_kmh" = [60, 80]
"""


def test_study_dataframe_equals_the_cli_study_csv(cli, tmp_path):
    sets = ["run.duration_s=0.5", "run.settle_time_s=0.1"]
    # The study file in a folder whose name holds an '=': still read as a path.
    spec = tmp_path / "duration=0.5" / "study.toml"
    spec.parent.mkdir()
    spec.write_text(STUDY)
    p = run_cli(cli, "study", str(spec), "-q", "--out", str(tmp_path / "cli"),
                *[f"--set={s}" for s in sets], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    cli_table = pd.read_csv(tmp_path / "cli" / "study.csv")
    df = locodyn.study(STUDY, jobs=2, set=sets)
    pd.testing.assert_frame_equal(df, cli_table)
    df_out = locodyn.study(str(spec), jobs=1, set=sets, out=tmp_path / "py")
    pd.testing.assert_frame_equal(df_out, cli_table)
    assert (tmp_path / "py" / "study.csv").read_text() == (tmp_path / "cli" / "study.csv").read_text()
