"""``hybridctl campaign CAMPAIGN.yaml``: many simulations under sampled perturbations, and their summary.

Loads and checks the campaign file (:mod:`hybrid.campaign.schema`), tries
every value it can give an option before any run, then runs the campaign on
the chosen executor and writes into ``--out DIR``: ``runs.csv`` and
``runs.jsonl`` (a row per run, written as runs finish), ``summary.json``,
``summary.txt`` and, with ``--plot``, a figure per swept option. The summary
is printed (``--json``: as JSON). A progress bar shows on a terminal only.

Ctrl-C stops the campaign: the rows finished so far stay readable and the
command that resumes it (``--resume``) is printed; exit status 130.
``--run N`` replays run ``N`` alone in this process (writing nothing) and
prints its row — the same row as in the campaign, but for ``wall_s``.

Exit status: 0 the campaign ran (whatever its success rate), 2 bad input
(nothing written), 130 interrupted.
"""

from __future__ import annotations

import argparse

__all__ = ["configure", "run", "replay_command"]


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the arguments of ``campaign`` (no heavy imports)."""
    parser.add_argument("campaign", metavar="CAMPAIGN",
                        help="campaign file (YAML), or the name of an embedded one (margins)")
    parser.add_argument("--out", metavar="DIR", help="output folder (default: campaign-NAME)")
    add_executor_arguments(parser)
    parser.add_argument("--seed", type=int, metavar="N", help="master seed (default: the file's seed)")
    parser.add_argument("--resume", action="store_true", help="continue an interrupted campaign in --out")
    parser.add_argument("--run", type=int, metavar="N", help="replay run N alone and print its row")
    parser.add_argument("--plot", action="store_true", help="draw success rate and error percentiles per option")
    parser.add_argument("--format", choices=("png", "svg"), default="png", help="figure format (default png)")
    parser.add_argument("--json", action="store_true", help="print the summary (or the replayed row) as JSON")


def add_executor_arguments(parser: argparse.ArgumentParser) -> None:
    """``--executor``, ``--workers``, ``--scheduler`` (shared with the batch ``verify``)."""
    parser.add_argument("--executor", choices=("local", "dask", "serial"), default="local",
                        help="local worker processes (default), a dask LocalCluster, or this process")
    parser.add_argument("--workers", type=int, metavar="N", help="worker processes (default: every core)")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="run on an existing Dask cluster (tcp://HOST:PORT); implies --executor dask")


def replay_command(name: str, run: int, seed: int | None = None) -> str:
    """The one command that replays run ``run`` of the campaign ``name`` (a file or an embedded name)."""
    import shlex

    return (f"hybridctl campaign {shlex.quote(name)} --run {run}"
            + (f" --seed {seed}" if seed is not None else ""))


def _load(args):
    """Campaign, job and plans, every input checked (nothing written yet)."""
    import dataclasses
    from pathlib import Path

    from automata.errors import HybridctlError
    from hybrid.campaign.runner import make_job
    from hybrid.campaign.schema import load_campaign
    from hybrid.campaign.targets import validate
    from hybrid.errors import CampaignError
    from hybrid.plan.format import load_trajectory
    from hybridctl.arguments import spec_argument
    from hybridctl.resources import default_spec_path, embedded_campaigns, embedded_trajectories

    path = Path(args.campaign)
    if not path.exists() and args.campaign in embedded_campaigns():
        path = embedded_campaigns()[args.campaign]
    campaign = load_campaign(path, default_spec=default_spec_path(), embedded=embedded_trajectories())
    if args.seed is not None:
        if args.seed < 0:
            raise CampaignError(f"expected a non-negative integer, found {args.seed}", where="--seed")
        campaign = dataclasses.replace(campaign, seed=args.seed)
    spec = spec_argument(str(campaign.spec))
    plans = []
    for k, source in enumerate(campaign.trajectories):
        try:
            plans.append(load_trajectory(source))
        except HybridctlError as exc:
            raise CampaignError(f"the trajectory is invalid: {exc}",
                                where=campaign.where(f"trajectories[{k}]")) from None
    validate(campaign, spec, plans)
    level = _settled_level(spec)  # first: the verifier's cache may spare the designs python-control
    job = make_job(campaign, spec, level=level)
    return campaign, job


def _settled_level(spec) -> float | None:
    """The verifier's settled level ``L`` of the spec (None when a mode has no certificate)."""
    from automata.errors import HybridctlError

    try:
        from verify.cache import spec_certificates
        from verify.penalties import Tolerance, settled_level

        return float(settled_level(spec_certificates(spec), Tolerance()))
    except HybridctlError:
        return None


class _Bar:
    """A one-line progress bar on stderr, on a terminal only."""

    def __init__(self, total: int, done: int) -> None:
        import sys

        self.stream = sys.stderr
        self.enabled = self.stream.isatty()
        self.total, self.done = total, done
        self.show()

    def step(self, n: int) -> None:
        self.done += n
        self.show()

    def show(self) -> None:
        if self.enabled and self.total:
            filled = 25 * self.done // self.total
            self.stream.write(f"\rcampaign [{'#' * filled}{'.' * (25 - filled)}] {self.done}/{self.total}")
            self.stream.flush()

    def close(self) -> None:
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()


def _replay(args, campaign, job) -> int:
    import json

    from hybrid.campaign.runner import run_one
    from hybrid.errors import CampaignError

    if not 0 <= args.run < campaign.total:
        raise CampaignError(f"expected a run between 0 and {campaign.total - 1}, found {args.run}", where="--run")
    row = run_one(job, args.run)
    print(json.dumps(row, indent=None if args.json else 2))
    return 0


def run(args: argparse.Namespace) -> int:
    """Run ``campaign``; return the exit status."""
    import importlib.util
    import json
    import sys
    from pathlib import Path

    from hybrid.errors import CampaignError

    if args.plot and importlib.util.find_spec("matplotlib") is None:
        raise CampaignError("--plot needs matplotlib: found it not installed; "
                            "expected it installed, with: python3 -m pip install 'hybridctl[plot]'", where="--plot")
    if args.run is not None and (args.resume or args.plot or args.out):
        raise CampaignError("found --run with --out, --resume or --plot; expected --run alone (it "
                            "replays one run and writes nothing)",
                            where="--run")
    campaign, job = _load(args)
    if args.run is not None:
        return _replay(args, campaign, job)
    from hybrid.campaign.executors import chunked, default_workers, execute
    from hybrid.campaign.output import RowWriter, columns, create, prepare
    from hybrid.campaign.runner import run_chunk
    from hybrid.campaign.summary import format_summary, summarize

    if args.workers is not None and args.workers < 1:  # before --out is touched
        raise CampaignError(f"expected a positive number of workers, found {args.workers}", where="--workers")
    out = Path(args.out or f"campaign-{campaign.name}")
    done = prepare(out, campaign, resume=args.resume)  # checks only: nothing is written before the executor runs
    missing = [k for k in range(campaign.total) if k not in done]
    workers = default_workers() if args.workers is None else args.workers
    results = execute(run_chunk, job, chunked(missing, workers), executor=args.executor, workers=workers,
                      scheduler=args.scheduler)
    create(out, campaign, resume=args.resume)
    writer = RowWriter(out, columns(campaign), done)
    bar = _Bar(campaign.total, len(done))
    seed = args.seed
    try:
        for _, rows in results:
            for row in rows:
                writer.add(row)
            bar.step(len(rows))
    except KeyboardInterrupt:
        results.close()
        bar.close()
        writer.close()
        import shlex

        resume = (f"hybridctl campaign {shlex.quote(args.campaign)} --out {shlex.quote(str(out))} --resume"
                  + (f" --seed {seed}" if seed is not None else ""))
        print(f"hybridctl campaign: interrupted after {len(writer.rows)} of {campaign.total} runs; the rows so far "
              f"are in {out / 'runs.csv'} and {out / 'runs.jsonl'}; resume with:\n  {resume}", file=sys.stderr)
        return 130
    bar.close()
    writer.close(ordered=True)
    summary = summarize(campaign, list(writer.rows.values()), replay=lambda k: replay_command(args.campaign, k, seed))
    text = format_summary(summary)
    (out / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n", encoding="utf-8")
    (out / "summary.txt").write_text(text + "\n", encoding="utf-8")
    if args.plot:
        from hybrid.campaign.plots import plot_campaign

        plot_campaign(summary, out, fmt=args.format)
    print(json.dumps(summary, indent=2) if args.json else text)
    return 0
