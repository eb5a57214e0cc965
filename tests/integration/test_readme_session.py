"""The README's curl session, run as pasted against a real server: it must work on a fresh
checkout with nothing but what `make run` installs. The session's commands are read from the
README itself (the first sh block under "## Use it"), with only the port changed."""

import os
import re
import subprocess
import tempfile

from harness import SOURCE_DIR, Checks, Server

checks = Checks("readme_session")
check = checks.check


def readme_session():
    with open(os.path.join(SOURCE_DIR, "README.md")) as f:
        text = f.read()
    use_it = text[text.index("## Use it"):]
    return re.search(r"```sh\n(.*?)```", use_it, re.S).group(1)


server = Server("--workers", "1")
try:
    session = readme_session()
    check("127.0.0.1:8080" in session, "the session talks to make run's address", session)
    work = tempfile.mkdtemp(prefix="buoyplan-readme-")
    os.symlink(os.path.join(SOURCE_DIR, "examples"), os.path.join(work, "examples"))
    script = "set -euo pipefail\n" + session.replace("127.0.0.1:8080", "127.0.0.1:%d" % server.port)
    run = subprocess.run(["bash", "-c", script], cwd=work, capture_output=True, text=True,
                         timeout=120)
    check(run.returncode == 0, "the session runs as pasted", run.stderr[-1500:])
    check('"succeeded"' in run.stdout, "the long-poll shows the job succeeded", run.stdout[-800:])
    for name, starts in [("plan.json", b"{"), ("plan.svg", b"<?xml"), ("plan.geojson", b"{")]:
        path = os.path.join(work, name)
        body = open(path, "rb").read() if os.path.exists(path) else b""
        check(body.startswith(starts) and len(body) > 200,
              "the session wrote %s" % name, body[:200])
    geojson = open(os.path.join(work, "plan.geojson")).read()
    check('"FeatureCollection"' in geojson, "plan.geojson is a FeatureCollection (the example "
          "has an origin)", geojson[:300])
finally:
    server.stop()
checks.exit()
