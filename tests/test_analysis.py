"""Waterfall, order analysis and whirl tracking on synthetic signals with known lines."""

import numpy as np
import pytest

from frbfast.analysis import measured, spectra, tracking
from frbfast.params import ParameterError

DT = 1.0 / 2000.0
T_BLOCK = 0.2  # 5 Hz resolution
D_RPM = 300.0
JUMP_RPM = 9000.0  # the whirl jumps from WR 0.45 to 0.30 here (t = 4 s)


def _runup_signals(seed=1, noise=0.05):
    """Shaft speed 50 + 25 t Hz over 8 s (3,000 to 15,000 RPM): 1x (2.0), 2x (0.3), a whirl of
    ratio 0.45 (1.0) that jumps to ratio 0.30 (1.5) at 9,000 RPM, Gaussian noise."""
    t = np.arange(0, 8.0, DT)
    phase = 2 * np.pi * (50 * t + 12.5 * t * t)  # integral of the shaft speed
    rpm = (50 + 25 * t) * 60
    whirl_a = np.where(t < 4.0, 1.0 * np.cos(0.45 * phase), 0.0)
    whirl_b = np.where(t >= 4.0, 1.5 * np.cos(0.30 * phase + 0.3), 0.0)
    rng = np.random.default_rng(seed)
    sync = 2.0 * np.cos(phase) + 0.3 * np.cos(2 * phase + 1)
    return t, rpm, sync, whirl_a, whirl_b, noise * rng.standard_normal(t.size)


def test_constant_tone_amplitude_and_frequency():
    t = np.arange(0, 2.0, DT)
    x = 3.0 * np.cos(2 * np.pi * 123.4 * t + 0.7)
    wf = spectra.waterfall(t, x, 6000.0 + 100.0 * t, t_block=T_BLOCK, d_rpm=1.0, rpm_range=(6100.0, 6100.0))
    ((f, a),) = tracking.find_peaks(wf.freq_hz, wf.amplitude[0], 0.5)
    assert abs(f - 123.4) < 0.01 * wf.resolution_hz
    assert abs(a - 3.0) < 0.003 * 3.0  # single-sided peak amplitude


def test_tracker_recovers_orders_whirl_ratios_and_the_jump():
    t, rpm, sync, wa, wb, noise = _runup_signals()
    wf = spectra.waterfall(t, sync + wa + wb + noise, rpm, t_block=T_BLOCK, d_rpm=D_RPM)
    lines = tracking.track(wf)
    kinds = {}
    for ln in lines:
        kinds.setdefault(ln.kind, []).append(ln)
    assert len(kinds["synchronous"]) == 1 and len(kinds["harmonic"]) == 1 and len(kinds["subsynchronous"]) == 2
    res = wf.resolution_hz
    for ln, ratio, amp in ((kinds["synchronous"][0], 1.0, 2.0), (kinds["harmonic"][0], 2.0, 0.3)):
        f_err = np.abs(np.array(ln.freq_hz) - ratio * np.array(ln.rpm) / 60)
        assert f_err.max() < res
        assert abs(np.median(ln.amplitude) - amp) < 0.03 * amp
    a, b = sorted(kinds["subsynchronous"], key=lambda ln: ln.rpm[0])
    for ln, ratio, amp in ((a, 0.45, 1.0), (b, 0.30, 1.5)):
        f_err = np.abs(np.array(ln.freq_hz) - ratio * np.array(ln.rpm) / 60)
        assert f_err.max() < res
        assert abs(np.median(ln.amplitude) - amp) < 0.03 * amp
    assert a.rpm[-1] <= JUMP_RPM + D_RPM and b.rpm[0] >= JUMP_RPM - D_RPM
    js = tracking.jumps(lines, wf)
    assert len(js) == 1 and abs(js[0]["rpm"] - JUMP_RPM) <= D_RPM


def test_bodies_are_labelled_from_ring_and_relative_signals():
    t, rpm, sync, wa, wb, noise = _runup_signals()
    # whirl a lives in the ring's motion, whirl b in the shaft's motion relative to the ring
    ring = 0.2 * sync + wa + noise
    rel = 0.8 * sync + wb + 0.1 * wa + noise
    shaft = ring + rel
    wfs = [spectra.waterfall(t, s, rpm, t_block=T_BLOCK, d_rpm=D_RPM) for s in (shaft, ring, rel)]
    lines = tracking.label_bodies(tracking.track(wfs[0]), wfs[1], wfs[2])
    sub = sorted([ln for ln in lines if ln.kind == "subsynchronous"], key=lambda ln: ln.rpm[0])
    assert [ln.body for ln in sub] == [tracking.RING_IN_HOUSING, tracking.SHAFT_IN_RING]
    js = tracking.jumps(lines, wfs[0])
    assert len(js) == 1 and abs(js[0]["rpm"] - JUMP_RPM) <= D_RPM
    r = tracking.whirl_ratios_at(lines, 6000.0)
    assert abs(r[tracking.RING_IN_HOUSING] - 0.45) < wfs[0].resolution_hz / 100.0
    assert r[tracking.SHAFT_IN_RING] is None


def test_order_spectra_put_fixed_orders_at_fixed_orders():
    t, rpm, sync, wa, wb, noise = _runup_signals()
    wf = spectra.waterfall(t, sync + noise, rpm, t_block=T_BLOCK, d_rpm=D_RPM)
    orders, amp = spectra.order_spectra(wf, max_order=2.5, n_orders=501)
    peak = orders[np.argmax(amp, axis=1)]
    assert np.all(np.abs(peak - 1.0) < 0.02)


def test_measured_csv_and_its_errors(tmp_path):
    t, rpm, sync, wa, wb, noise = _runup_signals()
    f = tmp_path / "m.csv"
    np.savetxt(f, np.column_stack([t, sync + wa + wb + noise, rpm]), delimiter=",", header="t,disp,speed", comments="")
    res = measured.analyse_csv(f, "disp", speed_col="speed", t_block=T_BLOCK, d_rpm=D_RPM, whirl_hz=(100.0,))
    s = res["summary"]
    assert len(s["jump_speeds_rpm"]) == 1 and abs(s["jump_speeds_rpm"][0] - JUMP_RPM) <= D_RPM
    assert abs(s["whirl_ratios"][0]["subsynchronous"][0] - 0.45) < 0.01
    same = measured.analyse_csv(f, "disp", rpm_range=(3000.0, rpm[-1]), t_block=T_BLOCK, d_rpm=D_RPM)
    assert same["summary"]["jump_speeds_rpm"] == s["jump_speeds_rpm"]
    from frbfast import report

    report.write_measured(res, tmp_path)
    assert (tmp_path / "waterfall_summary.json").exists() and (tmp_path / "waterfall.png").stat().st_size > 10000
    with pytest.raises(ParameterError, match="no column 'dsp'; columns are t, disp, speed"):
        measured.analyse_csv(f, "dsp", speed_col="speed")
    bad = tmp_path / "bad.csv"
    tt = t.copy()
    tt[100:] += 0.3 * DT
    np.savetxt(bad, np.column_stack([tt, sync]), delimiter=",", header="t,disp", comments="")
    with pytest.raises(ParameterError, match="non-uniform time base"):
        measured.analyse_csv(bad, "disp", rpm_range=(3000, 15000))
    short = tmp_path / "short.csv"
    np.savetxt(short, np.column_stack([t[:100], sync[:100]]), delimiter=",", header="t,disp", comments="")
    with pytest.raises(ParameterError, match="signal too short"):
        measured.analyse_csv(short, "disp", rpm_range=(3000, 15000), t_block=T_BLOCK)


def test_waterfall_cli_on_a_csv(tmp_path, capsys):
    from frbfast.cli import main

    t, rpm, sync, wa, wb, noise = _runup_signals()
    f = tmp_path / "m.csv"
    np.savetxt(f, np.column_stack([t, sync + wa + wb + noise]), delimiter=",", header="t,disp", comments="")
    assert (
        main(
            [
                "waterfall",
                str(f),
                "--signal",
                "disp",
                "--rpm-range",
                "3000",
                "15000",
                "--t-block",
                "0.2",
                "--d-rpm",
                "300",
                "--out",
                str(tmp_path / "o"),
                "--whirl-hz",
                "100",
            ]
        )
        == 0
    )
    assert "jump speeds (RPM)   9,000" in capsys.readouterr().out
    assert main(["waterfall", str(f), "--signal", "x", "--rpm-range", "3000", "15000"]) == 2
    assert "no column 'x'" in capsys.readouterr().err


def test_a_line_below_the_resolution_limit_is_no_line():
    """A tone 1.4 bins above 0 Hz (a slow whirl at low speed) is not resolved: no line; the same
    tone 4 bins up is one."""
    t = np.arange(0, 4.0, DT)
    rpm = 3000.0 + 1500.0 * t  # 50 .. 150 Hz shaft
    phase = 2 * np.pi * (50 * t + 12.5 * t * t)
    res = 1.0 / T_BLOCK
    slow = 1.0 * np.cos(2 * np.pi * 1.4 * res * t)  # 7 Hz: 1.4 bins
    wf = spectra.waterfall(t, 2.0 * np.cos(phase) + slow, rpm, t_block=T_BLOCK, d_rpm=D_RPM)
    assert all(min(ln.freq_hz) >= tracking.RESOLUTION_BINS * res for ln in tracking.track(wf))
    assert not [ln for ln in tracking.track(wf) if ln.kind == "subsynchronous"]
    clear = 1.0 * np.cos(2 * np.pi * 4.0 * res * t)  # 20 Hz: 4 bins
    wf = spectra.waterfall(t, 2.0 * np.cos(phase) + clear, rpm, t_block=T_BLOCK, d_rpm=D_RPM)
    sub = [ln for ln in tracking.track(wf) if ln.kind == "subsynchronous"]
    assert len(sub) == 1 and abs(np.median(sub[0].freq_hz) - 4.0 * res) < 0.1 * res


def test_resolved_keeps_the_stronger_of_two_close_peaks():
    peaks = [(100.0, 1.0), (107.0, 3.0), (130.0, 0.5), (5.0, 9.0)]
    assert tracking.resolved(peaks, df=5.0) == [(107.0, 3.0), (130.0, 0.5)]


def test_a_whirl_that_only_becomes_resolvable_is_no_jump():
    """A whirl of constant ratio 0.1 present from the start becomes resolvable as the speed rises:
    its line starts there, but that is no jump; a whirl that starts at a resolvable frequency is."""
    t = np.arange(0, 8.0, DT)
    phase = 2 * np.pi * (50 * t + 12.5 * t * t)
    rpm = (50 + 25 * t) * 60
    sync = 2.0 * np.cos(phase)
    slow = 1.0 * np.cos(0.1 * phase)  # 5 .. 25 Hz: 1 .. 5 bins of 5 Hz
    wf = spectra.waterfall(t, sync + slow, rpm, t_block=T_BLOCK, d_rpm=D_RPM)
    sub = [ln for ln in tracking.track(wf) if ln.kind == "subsynchronous"]
    assert len(sub) == 1 and sub[0].blocks[0] > 0 and tracking.onset_at_resolution_limit(sub[0], wf)
    assert tracking.jumps(sub, wf) == []
    late = np.where(t >= 4.0, 1.0 * np.cos(0.45 * phase), 0.0)  # appears at 9,000 RPM, 67 Hz
    wf = spectra.waterfall(t, sync + late, rpm, t_block=T_BLOCK, d_rpm=D_RPM)
    js = tracking.jumps(tracking.track(wf), wf)
    assert len(js) == 1 and abs(js[0]["rpm"] - JUMP_RPM) <= D_RPM and "appears" in js[0]["events"][0]


def test_a_run_below_the_resolvable_speeds_is_named_as_such():
    """A whirl ratio resolves from four frequency resolutions 4 / t_block up (4,800 RPM at 0.05 s): a run
    that ends below that speed gets that said, not a speed range that runs backwards."""
    rpm = np.linspace(0.0, 1250.0, 5001)
    assert spectra.resolvable_range(np.linspace(0.0, 9000.0, 11), 0.05) == (4800.0, 9000.0)
    with pytest.raises(ParameterError, match=r"the shaft reaches 1,250 RPM; whirl ratios resolve from 4,800 RPM up"):
        spectra.resolvable_range(rpm, 0.05)
