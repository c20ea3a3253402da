"""Helpers for the command-line tests: run the crush program and check what it says."""
import json
import os
import subprocess
import tempfile
import unittest

CRUSH = os.environ.get("CRUSH_BIN", "crush")
SOURCE_DIR = os.environ.get("CRUSH_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN_DIR = os.environ.get("CRUSH_BIN_DIR", os.path.dirname(CRUSH))
SANITIZED = os.environ.get("CRUSH_SANITIZED", "0") in ("1", "ON", "TRUE", "true")
DATA_DIR = os.path.join(SOURCE_DIR, "tests", "data")


def run(*args, stdin=None, timeout=600, cwd=None):
    """Runs crush with args; returns (exit status, stdout, stderr)."""
    p = subprocess.run([CRUSH, *map(str, args)], input=stdin, capture_output=True, text=True,
                       timeout=timeout, cwd=cwd)
    return p.returncode, p.stdout, p.stderr


def run_json(*args, **kw):
    """Runs crush with args (which include --json); returns the parsed JSON object."""
    rc, out, err = run(*args, **kw)
    if rc != 0:
        raise AssertionError(f"crush {' '.join(map(str, args))} exited {rc}: {err}")
    return json.loads(out)


class CrushTestCase(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="crush-cli-")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def assertUsageError(self, args, *names, status=2):
        """crush args exits with `status`, one line on stderr that mentions each of names."""
        rc, out, err = run(*args)
        self.assertEqual(rc, status, f"crush {args}: stderr {err!r}")
        lines = [l for l in err.splitlines() if l.strip()]
        self.assertEqual(len(lines), 1, f"crush {args}: expected one line on stderr, got {err!r}")
        for n in names:
            self.assertIn(str(n), lines[0])
        return lines[0]
