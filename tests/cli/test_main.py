"""The crush program: --help, --version, and usage errors (exit status 2, one line naming it)."""
import re
import unittest

from crushcli import CrushTestCase, run


class MainProgram(CrushTestCase):
    def test_version(self):
        rc, out, _ = run("--version")
        self.assertEqual(rc, 0)
        self.assertRegex(out.strip(), r"^crush \d+\.\d+\.\d+$")

    def test_help_lists_every_subcommand(self):
        rc, out, _ = run("--help")
        self.assertEqual(rc, 0)
        for sub in ("fit", "pack", "test", "campaign", "calibrate", "study"):
            self.assertRegex(out, rf"\n\s+{sub}\s")

    def test_each_subcommand_has_help(self):
        for sub in ("fit", "pack", "test", "campaign", "calibrate", "study"):
            rc, out, _ = run(sub, "--help")
            self.assertEqual(rc, 0, sub)
            self.assertIn("Usage", out)

    def test_unknown_subcommand(self):
        self.assertUsageError(["bogus"], "unknown subcommand", "'bogus'")

    def test_unknown_option(self):
        self.assertUsageError(["--frobnicate"], "unknown option", "'--frobnicate'")
        for sub in ("fit", "pack", "test", "campaign", "calibrate", "study"):
            self.assertUsageError([sub, "--frobnicate"], "unknown option", "'--frobnicate'", sub)

    def test_no_subcommand(self):
        self.assertUsageError([], "subcommand is required")


if __name__ == "__main__":
    unittest.main()
