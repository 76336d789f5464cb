"""Waterfall and order spectra of run-up signals (docs/frb-model.md section 6, thesis [2.23]-[2.24]).

A waterfall is a stack of spectra, one per shaft speed on a grid every ``d_rpm``: the block of
length ``t_block`` centred on the time the shaft reaches that speed, mean removed, Hann-windowed,
Fourier transformed. Amplitudes are **single-sided peak amplitudes in the signal's unit**
(micrometres for the displacement signals of a run-up): a sinusoid A cos(2 pi f t) reads A at
f (to within the window's scalloping, which the peak interpolation of
:mod:`frbfast.analysis.tracking` removes). With w the window and X the DFT of the windowed block,

    A_k = 2 |X_k| / sum(w),    f_k = k / (n dt),   frequency resolution 1 / t_block,

and the speed smear of a block is w_s' t_block. The default t_block = 0.05 s balances the two at
the thesis run-up rate (25,000 RPM/s: 20 Hz resolution against 21 Hz smear).

A complex signal x + i y (an orbit) gives the full spectrum instead: positive frequencies are
forward whirl, negative backward, A_k = |X_k| / sum(w).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..params import ParameterError

DEFAULT_T_BLOCK_S = 0.05
DEFAULT_D_RPM = 1000.0


@dataclass
class Waterfall:
    """Spectra against shaft speed.

    rpm : (m,) shaft speed of each block (RPM);  t_centre : (m,) block centre times (s)
    shaft_hz : (m,) shaft speed (Hz) at the centres;  freq_hz : (k,) frequency axis
    amplitude : (m, k) single-sided peak amplitude (complex input: full spectrum, see module doc)
    t_block : block length (s);  unit : amplitude unit;  label : what the signal is
    """

    rpm: np.ndarray
    t_centre: np.ndarray
    shaft_hz: np.ndarray
    freq_hz: np.ndarray
    amplitude: np.ndarray
    t_block: float
    unit: str = ""
    label: str = ""

    @property
    def resolution_hz(self):
        return 1.0 / self.t_block


def resolvable_range(shaft_rpm, t_block):
    """(lo, hi) speed range (RPM) for whirl analysis: from where the shaft frequency spans four
    frequency resolutions 1 / t_block (below it a whirl ratio cannot be resolved) to the end;
    ParameterError where the shaft never gets there."""
    lo, hi = max(4.0 * 60.0 / t_block, float(shaft_rpm[0])), float(shaft_rpm[-1])
    if hi < lo:
        raise ParameterError(
            f"the shaft reaches {hi:,.0f} RPM; whirl ratios resolve from {lo:,.0f} RPM up (four "
            f"frequency resolutions 1 / t_block at t_block = {t_block:g} s)"
        )
    return lo, hi


def check_time_base(t, name="t", rtol=1e-6):
    """Sampling interval of a uniform time base; ParameterError naming what is wrong otherwise."""
    t = np.asarray(t, float)
    if t.ndim != 1 or t.size < 3:
        raise ParameterError(f"{name}: need at least 3 samples, got {t.size}")
    d = np.diff(t)
    dt = float(np.median(d))
    if not dt > 0:
        raise ParameterError(f"{name}: times must increase (median step {dt:g} s)")
    bad = np.abs(d - dt) > rtol * dt + 1e-12 * abs(t[-1])
    if np.any(bad):
        i = int(np.argmax(bad))
        raise ParameterError(
            f"{name}: non-uniform time base: step {d[i]:.6g} s at t = {t[i]:.6g} s, "
            f"the median step is {dt:.6g} s (resample the signal to a constant interval)"
        )
    return dt


def waterfall(t, signal, shaft_rpm, t_block=DEFAULT_T_BLOCK_S, d_rpm=DEFAULT_D_RPM, rpm_range=None, unit="", label="", pad=1):
    """Waterfall of ``signal`` (real or complex, sampled at the uniform times ``t``, s) against
    the shaft speed ``shaft_rpm`` (RPM at each sample, increasing).

    Blocks are centred on the times the shaft reaches rpm_range[0], + d_rpm, ... (default: the
    whole run, from the first speed at which a whole block fits). ``pad`` zero-pads each block
    to pad times its length (finer frequency sampling, same resolution).
    """
    t = np.asarray(t, float)
    x = np.asarray(signal)
    s = np.asarray(shaft_rpm, float)
    dt = check_time_base(t)
    if x.shape != t.shape or s.shape != t.shape:
        raise ParameterError(f"signal and shaft speed need one value per time sample ({t.size}); got {x.shape} and {s.shape}")
    if not (t_block > 0 and np.isfinite(t_block)):
        raise ParameterError(f"t_block = {t_block!r} s: must be a positive duration")
    if not (d_rpm > 0 and np.isfinite(d_rpm)):
        raise ParameterError(f"d_rpm = {d_rpm!r}: must be a positive speed step (RPM)")
    n = int(round(t_block / dt))
    if n < 8:
        raise ParameterError(f"t_block = {t_block:g} s holds only {n} samples at dt = {dt:g} s; need at least 8")
    if n > t.size:
        raise ParameterError(f"signal too short: {t.size * dt:.4g} s of data, one block needs t_block = {t_block:g} s")
    if np.any(np.diff(s) < 0):
        raise ParameterError("shaft speed must not decrease along the signal (a run-up); give a monotone speed or a --rpm-range")
    half = n // 2
    lo_rpm = s[half] if rpm_range is None else float(rpm_range[0])
    hi_rpm = s[t.size - n + half] if rpm_range is None else float(rpm_range[1])
    grid = np.arange(np.ceil(lo_rpm / d_rpm) * d_rpm, hi_rpm + 1e-9 * d_rpm, d_rpm)
    win = np.hanning(n + 2)[1:-1]  # Hann without the zero end points
    nfft = n * max(1, int(pad))
    cplx = np.iscomplexobj(x)
    rows, centres, rpms, hz = [], [], [], []
    for r in grid:
        i = int(np.searchsorted(s, r))
        i0 = i - half
        if i >= t.size or i0 < 0 or i0 + n > t.size:
            continue
        b = x[i0 : i0 + n]
        b = (b - b.mean()) * win
        if cplx:
            X = np.fft.fftshift(np.fft.fft(b, nfft))
            rows.append(np.abs(X) / win.sum())
        else:
            X = np.fft.rfft(b, nfft)
            a = 2.0 * np.abs(X) / win.sum()
            a[0] *= 0.5
            rows.append(a)
        centres.append(t[i])
        rpms.append(r)
        hz.append(s[i] / 60.0)
    if not rows:
        raise ParameterError(
            f"no block of t_block = {t_block:g} s fits in the speed range {lo_rpm:,.0f} .. {hi_rpm:,.0f} RPM of the signal"
        )
    freq = np.fft.fftshift(np.fft.fftfreq(nfft, dt)) if cplx else np.fft.rfftfreq(nfft, dt)
    return Waterfall(
        rpm=np.array(rpms),
        t_centre=np.array(centres),
        shaft_hz=np.array(hz),
        freq_hz=freq,
        amplitude=np.array(rows),
        t_block=n * dt,
        unit=unit,
        label=label,
    )


def order_spectra(wf, reference_hz=None, max_order=2.5, n_orders=501):
    """The waterfall against orders of a reference speed: amplitude (m, n_orders) at
    order = f / f_ref, f_ref = the shaft speed (default) or e.g. the ring speed (Hz, (m,))."""
    ref = wf.shaft_hz if reference_hz is None else np.asarray(reference_hz, float)
    orders = np.linspace(0.0, max_order, n_orders)
    amp = np.zeros((len(wf.rpm), n_orders))
    for i in range(len(wf.rpm)):
        if ref[i] > 0:
            amp[i] = np.interp(orders * ref[i], wf.freq_hz, wf.amplitude[i], left=0.0, right=0.0)
    return orders, amp
