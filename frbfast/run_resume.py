"""Where a resumed run starts: the store's own resume point, or, for a run extended to a later ``t_end``,
the start of its last chunk; and what makes a run differ from the one its store holds, by name."""

from __future__ import annotations

from .models import registry
from .store import StoreError, fingerprint, jsonable


def _default_h_max(settings):
    """Whether a run's settings hold h_max at its default, the run's t_end (a bound that binds only on a step
    that would pass the end: runs to different ends with it take the same steps before the earlier end)."""
    return settings.get("h_max") == settings.get("t_end")


def extension_start(out, meta, settings, case, p, fp):
    """Where a run extended to a later ``t_end`` starts (``resume`` with a new ``t_end`` alone): the record of
    the start of the stored run's last chunk (a complete run; that chunk's last step was cut to the old end)
    or its resume point (an interrupted run). Every step before that point was taken as a run to the new
    end takes it (no step before a run's last chunk reaches its end, and h_max defaults to t_end, which
    binds only on a step that would pass the end), so the extended run is bit-identical to one made to the
    new end at once. StoreError naming what differs otherwise."""
    stored = dict(meta.get("settings") or {})
    old_end = stored.get("t_end")
    same = dict(stored, t_end=settings["t_end"])
    if _default_h_max(stored) and _default_h_max(settings):
        same["h_max"] = settings["h_max"]
    if fingerprint(p, stored) != meta.get("fingerprint") or fingerprint(p, same) != fp or not isinstance(old_end, (int, float)):
        raise StoreError(
            f"store {str(out)!r} holds a different run: {differences(meta, settings, case)}; "
            "resume with the run's own settings, or start it afresh without --resume"
        )
    if meta.get("status") not in ("complete", "interrupted"):
        raise StoreError(
            f"t_end = {settings['t_end']!r} s: store {str(out)!r} holds a run that is "
            f"{meta.get('status')!r} ({meta.get('message') or 'no message'}); resume extends a complete "
            "or interrupted run only"
        )
    if settings["t_end"] < old_end:
        raise StoreError(
            f"t_end = {settings['t_end']!r} s: store {str(out)!r} holds a run to t_end = {old_end!r} s; "
            "resume extends a run to a later t_end only (read the stored run's first rows instead)"
        )
    record = dict(resume=meta["resume"], stats=meta["stats"]) if meta["status"] == "interrupted" else meta.get("extend_from")
    # with h_max the default (the old t_end), a step size at the start as large as it may have been capped by it
    capped = record is not None and _default_h_max(stored) and float(record["resume"]["state"][1]) >= old_end
    if record is None or capped:
        raise StoreError(
            f"store {str(out)!r}: its run to t_end = {old_end!r} s cannot be extended bit for bit "
            + (
                "(it was written by an older frbfast)"
                if record is None
                else "(its last chunk began with a step as long as the run)"
            )
            + f"; run to t_end = {settings['t_end']!r} s afresh without --resume"
        )
    return record


def differences(meta, settings, case):
    """What makes a resumed run differ from its store's: the settings by name, else the case."""
    stored = meta.get("settings") or {}
    defaulted = _default_h_max(stored) and _default_h_max(settings)
    diff = [
        f"{k} = {settings[k]!r} (the store's run: {stored.get(k)!r})"
        for k in settings
        if jsonable(settings[k]) != stored.get(k) and not (k == "h_max" and defaulted)
    ]
    if diff:
        return ", ".join(diff)
    toml = registry.case_record(case).get("case_toml")
    if toml is not None and meta.get("case_toml") is not None and toml != meta["case_toml"]:
        old = dict(line.split(" = ", 1) for line in meta["case_toml"].splitlines() if " = " in line)
        new = dict(line.split(" = ", 1) for line in toml.splitlines() if " = " in line)
        keys = [k for k in sorted(set(old) | set(new)) if old.get(k) != new.get(k)]
        if keys:
            return ", ".join(f"{k} = {new.get(k, '(unset)')} (the store's run: {old.get(k, '(unset)')})" for k in keys)
    return f"case {case.name!r} is not the case of the store's run (its parameters differ)"
