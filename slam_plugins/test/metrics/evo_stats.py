"""Prints the statistics of an evo --save_results zip, one "name value" a
line (shortest round-trip repr), plus "count", the length of its error array.
Run with the evo virtualenv's python (numpy is needed for the array)."""
import io
import json
import sys
import zipfile

import numpy as np


def main(path: str) -> int:
    with zipfile.ZipFile(path) as z:
        stats = json.loads(z.read("stats.json"))
        errors = np.load(io.BytesIO(z.read("error_array.npy")))
    for name, value in stats.items():
        print(name, repr(float(value)))
    print("count", len(errors))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
