"""The command line of report/generate.py: OUT [--quiet]; exit 2 with one line on stderr for bad input."""
import argparse
import sys
from pathlib import Path

from .common import InputProblem
from .html import write_report
from .loading import load_campaign


def main(argv=None):
    ap = argparse.ArgumentParser(description="HTML method-validation report of a `shearperm reproduce` OUT/ folder")
    ap.add_argument("out", type=Path, help="the campaign's output folder")
    ap.add_argument("--quiet", action="store_true", help="print only the path of index.html (and warnings)")
    args = ap.parse_args(argv)

    def log(message, always=False):
        if always or not args.quiet:
            sys.stderr.write(message.rstrip() + "\n")

    try:
        if not args.out.is_dir():
            raise InputProblem(f"{args.out}: missing; run `shearperm reproduce SCENE -o {args.out}`")
        campaign = load_campaign(args.out)
    except InputProblem as e:
        sys.stderr.write(f"{e}\n")
        return 2
    print(write_report(campaign, log))
    return 0
