"""Offline table builders (installed as ``frbfast.builders``; ``frbfast build-tables`` runs them)."""
