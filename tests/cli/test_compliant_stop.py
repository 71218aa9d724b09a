"""SIGTERM inside a long step of the compliant grasp: `cfsr run` polls the signal before every
substep and exits at once with status 143, its log finished (docs/reliability.md#signals)."""

import os
import re
import signal
import subprocess
import threading
import time

from conftest import BIN, run


def test_sigterm_ends_a_long_compliant_step_at_once(tmp):
    text = run(["scenario", "capture-detumble"], check=True).stdout
    # One compliant step of 8.3 million substeps (minutes of work) at 45 s, under the step limit.
    text = text.replace("rigid_after = 2.0", "rigid_after = 0.005")
    text = text.replace("compliant_dt = 0.0005", "compliant_dt = 6e-10")
    assert "rigid_after = 0.005" in text and "compliant_dt = 6e-10" in text
    scenario, mcap = tmp / "long_step.toml", tmp / "run.mcap"
    scenario.write_text(text)
    process = subprocess.Popen(
        [BIN, "run", str(scenario), "--mcap", str(mcap)], stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    stderr, engaged = [b""], threading.Event()

    def read():
        while chunk := os.read(process.stderr.fileno(), 4096):
            stderr[0] += chunk
            # Without a terminal the progress line of 50 % is step 9000, the grasp's engagement.
            if re.search(rb"t = 45\.0 s", stderr[0]):
                engaged.set()

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    try:
        assert engaged.wait(timeout=120), stderr[0].decode(errors="replace")
        time.sleep(1.0)  # well inside the compliant step
        sent = time.monotonic()
        process.send_signal(signal.SIGTERM)
        code = process.wait(timeout=60)
        elapsed = time.monotonic() - sent
    finally:
        if process.poll() is None:
            process.kill()
    reader.join(timeout=10)
    err = stderr[0].decode(errors="replace")
    assert code == 143, err
    assert elapsed < 5.0, f"exited {elapsed:.2f} s after SIGTERM"
    assert "interrupted by SIGTERM at t = 45.000 s" in err, err
    assert mcap.exists() and not (tmp / ".run.mcap.partial").exists()
