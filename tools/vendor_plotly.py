"""Fetch, or check, the partial bundle of plotly.js that the interactive report embeds.

The report (``slungload/report/interactive.py``) draws with plotly.js's ``gl3d`` partial
bundle (the core, the 2D ``scatter`` trace and the 3D traces, ``scatter3d`` among them):
about a third of the full bundle's size, so that a page is smaller and opens sooner
(``docs/performance.md``, measured by ``benchmarks/bench_report.py``). It ships in
``slungload/report/assets/`` with its licence (MIT) and a record of where it came from
(``plotly-gl3d.json``: the npm package, its version, the registry's sha512 of the tarball
and the file's sha256).

Usage (from the repository root)::

    python tools/vendor_plotly.py --check          # the shipped file matches its record
    python tools/vendor_plotly.py [--version V]    # fetch V from the npm registry

Fetching needs the npm registry (https://registry.npmjs.org); checking needs nothing.
"""

from __future__ import annotations

import argparse
import base64
import hashlib
import io
import json
import sys
import tarfile
import urllib.request
from pathlib import Path

ASSETS = Path(__file__).resolve().parents[1] / "slungload" / "report" / "assets"
BUNDLE = ASSETS / "plotly-gl3d.min.js"
LICENSE = ASSETS / "plotly-gl3d.LICENSE"
RECORD = ASSETS / "plotly-gl3d.json"
PACKAGE = "plotly.js-gl3d-dist-min"
REGISTRY = "https://registry.npmjs.org"


def check() -> int:
    """0 if the shipped bundle's sha256 is the one recorded, else 1."""
    record = json.loads(RECORD.read_text(encoding="utf-8"))
    digest = hashlib.sha256(BUNDLE.read_bytes()).hexdigest()
    if digest != record["sha256"]:
        print(f"{BUNDLE} does not match {RECORD} (sha256 {digest})", file=sys.stderr)
        return 1
    print(f"{BUNDLE.name}: {PACKAGE} {record['version']}, sha256 matches")
    return 0


def fetch(version: str | None) -> int:
    """Download the package's tarball, check it against the registry, write the files."""
    with urllib.request.urlopen(f"{REGISTRY}/{PACKAGE}", timeout=60) as r:
        meta = json.load(r)
    version = version or meta["dist-tags"]["latest"]
    dist = meta["versions"][version]["dist"]
    with urllib.request.urlopen(dist["tarball"], timeout=120) as r:
        blob = r.read()
    algo, _, want = dist["integrity"].partition("-")
    got = base64.b64encode(hashlib.new(algo, blob).digest()).decode()
    if got != want:
        print(f"{dist['tarball']}: {algo} {got} is not the registry's {want}", file=sys.stderr)
        return 1
    with tarfile.open(fileobj=io.BytesIO(blob), mode="r:gz") as tar:
        js = tar.extractfile("package/plotly-gl3d.min.js").read()
        lic = tar.extractfile("package/LICENSE").read()
    BUNDLE.write_bytes(js)
    LICENSE.write_bytes(lic)
    RECORD.write_text(json.dumps({
        "package": PACKAGE, "version": version, "tarball": dist["tarball"],
        "integrity": dist["integrity"], "sha256": hashlib.sha256(js).hexdigest(),
        "license": "MIT"}, indent=2) + "\n", encoding="utf-8")
    print(f"wrote {BUNDLE} ({len(js) / 1e6:.2f} MB, {PACKAGE} {version}), {LICENSE.name}, "
          f"{RECORD.name}")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="check the shipped file, offline")
    ap.add_argument("--version", default=None, help="the version to fetch (default latest)")
    args = ap.parse_args(argv)
    return check() if args.check else fetch(args.version)


if __name__ == "__main__":
    sys.exit(main())
