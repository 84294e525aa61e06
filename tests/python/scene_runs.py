"""What the Python CI tests share: running a shipped scene through the CLI, and collecting failed checks."""
import json
import os
import shutil
import subprocess


class SceneRuns:
    """Runs protocols/SCENE with `binary` into `scratch`/NAME; `check` records failures."""

    def __init__(self, binary, source, scratch):
        self.binary, self.source, self.scratch = binary, source, scratch
        self.failures = []
        os.makedirs(scratch, exist_ok=True)

    def check(self, condition, what):
        if not condition:
            self.failures.append(what)
            print("FAILED:", what)

    def run(self, name, scene, *sets):
        """The run directory and its summary.json, after `edwards run` with each `--set`."""
        out = os.path.join(self.scratch, name)
        shutil.rmtree(out, ignore_errors=True)
        cmd = [self.binary, "run", os.path.join(self.source, "protocols", scene), "--out", out, "--quiet"]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "summary.json")) as f:
            return out, json.load(f)
