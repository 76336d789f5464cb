"""Response surfaces over a sweep's rows: a Gaussian process or a quadratic fit with its
cross-validated error and a permutation p-value, and where it says an output stays above or below
a bound."""

from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass

import numpy as np

from .. import params


@dataclass
class ResponseSurface:
    """A fitted model output = f(parameters) with its cross-validated error.

    inputs : parameter names;  lo, hi : their sampled ranges (inputs are scaled to [0, 1]);
    cv_rmse, cv_r2 : k-fold cross-validated root-mean-square error (output units) and R^2.
    """

    output: str
    inputs: list
    lo: np.ndarray
    hi: np.ndarray
    model: object
    kind: str
    cv_rmse: float
    cv_r2: float
    n: int
    p_value: float = math.nan
    fit_notes: tuple = ()  # what the optimiser reported (a hyperparameter at its bound), in words

    def predict(self, x):
        """Prediction at parameter rows x (n, len(inputs)) or a dict of equal-length arrays."""
        if isinstance(x, dict):
            x = np.column_stack([np.atleast_1d(np.asarray(x[k], float)) for k in self.inputs])
        x = np.atleast_2d(np.asarray(x, float))
        return self.model.predict((x - self.lo) / (self.hi - self.lo))

    def where(self, param, above=None, below=None, fixed=None, n=401):
        """Values of ``param`` (over its sampled range, the others at ``fixed`` or mid-range) where
        the predicted output is above / below the given bounds: a list of [lo, hi] intervals."""
        j = self.inputs.index(param)
        mid = 0.5 * (self.lo + self.hi)
        for k, v in (fixed or {}).items():
            mid[self.inputs.index(k)] = v
        xs = np.linspace(self.lo[j], self.hi[j], n)
        X = np.tile(mid, (n, 1))
        X[:, j] = xs
        y = self.predict(X)
        ok = np.ones(n, bool)
        if above is not None:
            ok &= y > above
        if below is not None:
            ok &= y < below
        out, start = [], None
        for i in range(n):
            if ok[i] and start is None:
                start = xs[i]
            if start is not None and (not ok[i] or i == n - 1):
                out.append([float(start), float(xs[i] if ok[i] else xs[i - 1])])
                start = None
        return out

    @property
    def predictive(self):
        """True only if the fit predicts held-out runs better than their mean does (CV R^2 > 0)
        and better than fits to permuted outputs do (p_value <= SIGNIFICANCE)."""
        return bool(math.isfinite(self.cv_r2) and self.cv_r2 > 0.0 and self.p_value <= SIGNIFICANCE)

    def verdict(self):
        """What the cross-validated score says, in words."""
        if not self.predictive:
            why = (
                "no better than the mean of the runs"
                if not self.cv_r2 > 0.0
                else f"fits to randomly permuted outputs score as well (p = {self.p_value:.2f})"
            )
            text = f"predicts nothing: cross-validated R^2 = {self.cv_r2:.3f} ({why}; {self.n} runs)"
        else:
            text = (
                f"cross-validated R^2 = {self.cv_r2:.3f}, RMSE {self.cv_rmse:.4g}, p = {self.p_value:.2f} "
                f"against permuted outputs ({self.n} runs)"
            )
        return text + "".join(f"; {n}" for n in self.fit_notes)

    def as_dict(self):
        return {
            "output": self.output,
            "inputs": self.inputs,
            "kind": self.kind,
            "n": self.n,
            "cv_rmse": self.cv_rmse,
            "cv_r2": self.cv_r2,
            "p_value": self.p_value,
            "predictive": self.predictive,
            "verdict": self.verdict(),
            "fit_notes": list(self.fit_notes),
            "ranges": {k: [float(a), float(b)] for k, a, b in zip(self.inputs, self.lo, self.hi)},
        }


def response_surface(rows, inputs, output, kind="gp", folds=5, seed=0):
    """Fit ``output`` against ``inputs`` over the complete runs (Gaussian process with an
    anisotropic RBF kernel and a noise term, or a quadratic polynomial), scaled inputs, and its
    k-fold cross-validated error."""
    from sklearn.model_selection import KFold, cross_val_predict

    params.check_choice("kind", kind, ("gp", "poly"))
    ok = [r for r in rows if r.get("status") == "complete" and np.isfinite(float(r.get(output, math.nan)))]
    if len(ok) < max(folds, 3):
        raise params.ParameterError(
            f"response surface of {output!r}: {len(ok)} complete runs with a value; need at least {max(folds, 3)}"
        )
    X = np.array([[float(r[k]) for k in inputs] for r in ok])
    y = np.array([float(r[output]) for r in ok])
    lo, hi = X.min(axis=0), X.max(axis=0)
    hi = np.where(hi > lo, hi, lo + 1.0)
    Xs = (X - lo) / (hi - lo)
    model = _regressor(kind, len(inputs), seed)
    with _optimiser_notes(inputs) as notes:
        pred = cross_val_predict(model, Xs, y, cv=KFold(n_splits=folds, shuffle=True, random_state=seed))
        model.fit(Xs, y)
    rmse = float(np.sqrt(np.mean((pred - y) ** 2)))
    ss = float(np.sum((y - y.mean()) ** 2))
    r2 = float(1.0 - np.sum((pred - y) ** 2) / ss) if ss > 0 else math.nan
    p_value = _permutation_p_value(model, Xs, y, folds, seed)
    return ResponseSurface(
        output=output,
        inputs=list(inputs),
        lo=lo,
        hi=hi,
        model=model,
        kind=kind,
        cv_rmse=rmse,
        cv_r2=r2,
        n=len(ok),
        p_value=p_value,
        fit_notes=tuple(notes),
    )


@contextlib.contextmanager
def _optimiser_notes(inputs):
    """Collect scikit-learn's ConvergenceWarnings of the block as notes in words (a list, filled on
    exit): a Gaussian process whose length scale for a parameter reaches its upper bound says the output
    does not vary with that parameter over the sampled range; one at the lower bound, that it varies
    faster than the runs resolve; the noise level at a bound, that the runs are (or are not) noise-free."""
    import re
    import warnings

    from sklearn.exceptions import ConvergenceWarning

    notes = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ConvergenceWarning)
        yield notes
    said = set()
    for w in caught:
        if not issubclass(w.category, ConvergenceWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)  # not ours to handle
            continue
        text = str(w.message)
        m = re.search(r"dimension (\d+) of parameter (\S+) is close to the specified (upper|lower) bound", text)
        if m and "length_scale" in m.group(2):
            name = inputs[int(m.group(1))] if int(m.group(1)) < len(inputs) else m.group(1)
            note = (
                f"the fit finds no variation with {name} over the sampled range (its length scale at the upper bound)"
                if m.group(3) == "upper"
                else f"the output varies with {name} faster than the runs resolve (its length scale at the lower bound)"
            )
        elif m and "noise_level" in m.group(2):
            note = (
                "the runs look noise-free to the fit (its noise level at the lower bound)"
                if m.group(3) == "lower"
                else "the fit takes the runs' variation for noise (its noise level at the upper bound)"
            )
        else:
            note = f"the fit's optimiser: {text.splitlines()[0]}"
        if note not in said:
            said.add(note)
            notes.append(note)


N_PERMUTATIONS = 19  # the smallest p-value: 1 / (N + 1) = 0.05
SIGNIFICANCE = 0.05


def _permutation_p_value(model, Xs, y, folds, seed):
    """p-value of the fit's cross-validated R^2 against fits to randomly permuted outputs
    (sklearn's permutation_test_score): the chance that a fit to outputs unrelated to the inputs
    scores as well. A fit on noise scores above 0 by chance often; this says how often."""
    import warnings

    from sklearn.base import clone
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.model_selection import KFold, permutation_test_score

    model = clone(model)
    if "n_restarts_optimizer" in model.get_params():
        model.set_params(n_restarts_optimizer=0)  # 20 x 5 fits: one optimiser start each
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        _, _, p = permutation_test_score(
            model,
            Xs,
            y,
            cv=KFold(n_splits=folds, shuffle=True, random_state=seed),
            n_permutations=N_PERMUTATIONS,
            scoring="r2",
            random_state=seed,
        )
    return float(p)


def _regressor(kind, d, seed):
    """The unfitted scikit-learn regressor of a response surface: a quadratic ridge fit or a GP."""
    if kind == "poly":
        from sklearn.linear_model import Ridge
        from sklearn.pipeline import make_pipeline
        from sklearn.preprocessing import PolynomialFeatures

        return make_pipeline(PolynomialFeatures(2), Ridge(alpha=1e-6))
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

    kernel = ConstantKernel(1.0) * RBF(length_scale=np.full(d, 0.5), length_scale_bounds=(1e-2, 1e2)) + WhiteKernel(
        1e-3, (1e-8, 1e0)
    )
    return GaussianProcessRegressor(kernel=kernel, normalize_y=True, random_state=seed, n_restarts_optimizer=2)
