"""Benchmark: the CPU time of writing ``servoelastic run``'s files, figures aside.

Prints (no assertions, not a test) for the bundled example (``--set K=V`` overrides, e.g.
``flight.roll_rate=20``), after one warm-up, the best of ``--repeats`` CPU times (s) of:

- ``roots.csv`` (``report.csv.write_roots_csv``, with its rows and size);
- ``envelope.csv`` (``report.envelope_csv.write_envelope_csv``);
- ``results.json``: ``report.results.results_dict`` and ``report.json_text.to_json``;
- ``report.md`` and ``report.html`` from it (``report.content.report_blocks`` and the two
  renderers, no figures);
- all of ``report.output.write_files(..., plots=False)``, as ``run --no-plots`` writes them.

Run: ``python benchmarks/bench_outputs.py [--repeats N] [--set K=V ...]``.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

from bench_result import cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--set", dest="overrides", action="append", default=[])
    args = parser.parse_args()
    from servoelastic.case.load import load_case
    from servoelastic.job.pipeline import run_pipeline
    from servoelastic.report.content import report_blocks
    from servoelastic.report.csv import write_roots_csv
    from servoelastic.report.envelope_csv import write_envelope_csv
    from servoelastic.report.html import render_html
    from servoelastic.report.json_text import to_json
    from servoelastic.report.markdown import render_markdown
    from servoelastic.report.output import write_files
    from servoelastic.report.results import CaseSource, results_dict

    result = run_pipeline(load_case(None, args.overrides))
    source = CaseSource(file=None, overrides=tuple(args.overrides))
    files = ["roots.csv", "results.json", "report.md", "report.html"]
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        roots = out / "roots.csv"
        data = results_dict(result, source, files)
        text = to_json(data)
        parsed = json.loads(text)
        blocks = report_blocks(parsed, [], figures_written=False)
        timed = {
            "roots.csv": lambda: write_roots_csv(roots, result),
            "results.json: results_dict": lambda: results_dict(result, source, files),
            "results.json: to_json": lambda: to_json(data),
            "report.md and .html: report_blocks": lambda: report_blocks(
                parsed, [], figures_written=False
            ),
            "report.md: render_markdown": lambda: render_markdown(blocks),
            "report.html: render_html": lambda: render_html(blocks, "t", {}),
        }
        if result.envelope is not None:
            envelope = result.envelope
            timed["envelope.csv"] = lambda: write_envelope_csv(out / "envelope.csv", envelope)
        whole = out / "whole"
        whole.mkdir()
        timed["write_files(plots=False), all"] = lambda: write_files(
            result, whole, source, plots=False
        )
        for fn in timed.values():
            fn()  # warm-up
        rows = len(roots.read_text().splitlines()) - 1
        print(
            f"bundled example {args.overrides or ''}: roots.csv {rows} rows, "
            f"{roots.stat().st_size / 1e6:.2f} MB; results.json {len(text) / 1e3:.0f} kB"
        )
        for name, fn in timed.items():
            print(f"  {name:40s} {cpu(fn, args.repeats):.4f} s CPU (best of {args.repeats})")


if __name__ == "__main__":
    main()
