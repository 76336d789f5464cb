"""Every temporary file or directory a test makes (a run-up without ``out``, a refused command's output
directory, a child process's) lands in the test's own temporary directory, which pytest removes: the
suite leaves nothing in the system's temporary directory."""

import tempfile

import pytest


@pytest.fixture(autouse=True)
def _temporary_files_stay_in_the_test(tmp_path, monkeypatch):
    own = tmp_path / "tmp"
    own.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(own))
    monkeypatch.setenv("TMPDIR", str(own))
    yield
