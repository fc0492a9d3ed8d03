#!/usr/bin/env python3
"""Prints catkin_test_results' summary plus an exact count of test cases
(Debian's catkin counts gtest files twice), lists every failing case with its
message, and exits non-zero on any failure, error or missing result."""
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path


def main(results_dir: str) -> int:
    root = Path(results_dir)
    proc = subprocess.run(["catkin_test_results", str(root)], capture_output=True, text=True)
    print(proc.stdout.strip())
    cases = failed = 0
    bad = []
    files = sorted(root.rglob("*.xml"))
    for f in files:
        if f.name.startswith("MISSING-"):
            bad.append(f"{f.relative_to(root)}: test produced no result (crashed or timed out)")
            failed += 1
            continue
        try:
            tree = ET.parse(f)
        except ET.ParseError as e:
            bad.append(f"{f.relative_to(root)}: unreadable result: {e}")
            failed += 1
            continue
        for case in tree.iter("testcase"):
            cases += 1
            for tag in ("failure", "error"):
                for node in case.findall(tag):
                    failed += 1
                    msg = (node.get("message") or node.text or "").strip().splitlines()
                    bad.append(f"{f.relative_to(root)}: {case.get('classname')}.{case.get('name')} {tag}: "
                               + " | ".join(msg[:4]))
    for line in bad:
        print("FAILED " + line)
    print(f"Test cases: {cases}, failed: {failed}, result files: {len(files)}")
    if not files:
        print("no test results found")
        return 1
    return 1 if failed or proc.returncode != 0 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "build/test_results"))
