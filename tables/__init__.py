"""The shipped look-up tables (installed as ``frbfast.tables``); see frbfast.film.tables."""
