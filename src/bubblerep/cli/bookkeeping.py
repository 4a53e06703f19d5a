"""The run's bookkeeping (bubblerep/bookkeeping/): ``run-record`` (the whole run's record), ``run-state``
(a stopped run kept and put back), ``stage-times`` and ``cluster-record`` (where a run's time went)."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..params import ParameterError


def _stage_times(args: argparse.Namespace) -> int:
    from ..bookkeeping.stage_times import markdown_table, read_benchmarks
    from ..io import write_text

    rows = read_benchmarks(args.logs)
    if not rows:
        raise ParameterError(f"no *.benchmark.tsv under {args.logs}")
    table = markdown_table(rows)
    if args.schedule:
        import json

        from ..bookkeeping.packing import kernel_packing, packing_table, run_packing

        try:
            kernel = kernel_packing(json.loads(Path(args.record).read_text())) if args.record else None
            table += "\nPacking:\n\n" + packing_table(run_packing(args.schedule, rows, args.cores), kernel)
        except (ValueError, OSError) as error:
            raise ParameterError(f"--schedule {args.schedule} / --record {args.record}: {error}") from None
    if args.other:
        from ..bookkeeping.stage_times import estimate_table, other_cpu_estimate

        here, there = args.cpus
        try:
            table += f"\nEstimated on {there}:\n\n" + estimate_table(
                other_cpu_estimate(rows, read_benchmarks(args.other)), here, there)
        except (ValueError, FileNotFoundError) as error:
            raise ParameterError(f"--other {args.other}: {error}") from None
    if args.out:
        print(f"wrote {write_text(args.out, table)}")
    else:
        print(table, end="")
    return 0


def _run_record(args: argparse.Namespace) -> int:
    from ..bookkeeping.run_record import run_recorded

    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        raise ParameterError("run-record needs a command after --, e.g. -- snakemake --cores 2 all")
    record = run_recorded(command, args.log, args.out)
    if args.final and record["exit_code"] == 0:  # the finished run's record, where the repository keeps it
        import json
        import shutil

        from ..io import write_text

        write_text(args.final, json.dumps(record, indent=1) + "\n")
        shutil.copyfile(args.log, Path(args.final).with_suffix(".log"))
        print(f"the run finished: its record and log copied to {args.final} and its .log")
    segment = record["segments"][-1]
    print(f"wrote {args.out}: segment {len(record['segments'])} {segment['wall_seconds']} s ({segment['state']}, "
          f"{segment['jobs_finished']} jobs finished), the run {record['wall_seconds']} s over "
          f"{len(record['segments'])} segment(s)")
    return record["exit_code"]


def _run_state(args: argparse.Namespace) -> int:
    from ..bookkeeping.run_state import restore_state, save_state

    folder = args.state or str(Path(args.root) / "runs" / args.run)
    if args.state_action == "save":
        manifest = save_state(args.run, args.root, folder)
        print(f"saved the finished part of run {args.run} to {folder} ({manifest}): commit that folder")
    else:
        restored = restore_state(args.run, args.root, folder)
        print(f"restored {restored} files of run {args.run} from {folder}" if restored
              else f"no saved state in {folder}: the run starts from nothing")
    return 0


def _cluster_record(args: argparse.Namespace) -> int:
    from ..bookkeeping.cluster_record import cluster_jobs, record_markdown, wall_seconds
    from ..bookkeeping.stage_times import read_benchmarks
    from ..io import write_text

    jobs = cluster_jobs(args.log, args.jobcomp, read_benchmarks(args.logs))
    local = wall_seconds(args.local_log) if args.local_log else None
    text = record_markdown(jobs, wall_seconds(args.log), local)
    if args.out:
        print(f"wrote {write_text(args.out, text)}")
    else:
        print(text, end="")
    return 0


def _training_clock(args: argparse.Namespace) -> int:
    from ..bookkeeping.training_clock import clock_table
    from ..io import write_text
    from .common import named_files

    text = clock_table(named_files(args.runs, "training-clock", "sac=docs/agents/runs/sac"))
    if args.out:
        print(f"wrote {write_text(args.out, text)}")
    else:
        print(text, end="")
    return 0


def _page_numbers(args: argparse.Namespace) -> int:
    from ..bookkeeping import page_numbers

    root = Path(args.root).resolve()
    if args.bind:
        ledger, unbound = page_numbers.bind(root, allow_pending=args.allow_pending)
        for line in unbound:
            print(line)
        if unbound:
            print(f"{len(unbound)} quotes have no source: cite the file each comes from (ledger unchanged)")
            return 1
        path = page_numbers.write_ledger(root, ledger)
        print(f"wrote {path}: {sum(map(len, ledger['bound'].values()))} quotes bound, "
              f"{sum(map(len, ledger['pending'].values()))} pending")
    problems = page_numbers.check(root)
    for line in problems:
        print(line)
    print(f"{len(problems)} problems")
    return 1 if problems else 0


def _register_stage_times(stages) -> None:
    """``stage-times``: its parser (register's longest)."""
    times = stages.add_parser("stage-times", help="the stage-time table (Markdown) from Snakemake's benchmark files",
                           description="Reads LOGS/**/*.benchmark.tsv (every rule's benchmark: file) and prints two "
                                       "Markdown tables: per stage (jobs, summed wall and CPU time, cores busy, "
                                       "peak memory: the paper-run page's table), then per job with a subtotal "
                                       "per stage and the total. With --schedule (the run's Snakemake log), a third: "
                                       "the packing (wall time against core-minutes / cores, the idle core-minutes "
                                       "with no job and held by a job, the tail), from that run alone; with "
                                       "--record (its run-record), also by the kernel's count of its CPU time "
                                       "(the benchmark files sample it every 30 s). With "
                                       "--other (another CPU's benchmark files of the same jobs, an older run), a "
                                       "fourth: this run's CPU time per stage carried over to that CPU by the two "
                                       "CPUs' ratio on the jobs both timed, an estimate.",
                           epilog="example: bubblerep stage-times --logs logs/paper --schedule logs/paper_run.log "
                                  "--record docs/paper_run.json "
                                  "--other docs/paper_run_xeon/stage_times --cpus 'AMD EPYC' 'Intel Xeon'")
    times.add_argument("--logs", required=True, metavar="DIR", help="a run's log folder, e.g. logs/paper")
    times.add_argument("--schedule", metavar="FILE.log",
                    help="the same run's Snakemake log (run-record --log): add the packing table")
    times.add_argument("--record", metavar="FILE.json",
                       help="the same run's record (run-record): add the packing by the kernel's count")
    times.add_argument("--cores", type=int, default=2, metavar="N", help="the run's --cores (default 2)")
    times.add_argument("--other", metavar="DIR",
                       help="another CPU's benchmark files of the same jobs: add the estimate")
    times.add_argument("--cpus", nargs=2, default=("this CPU", "the other CPU"), metavar=("HERE", "OTHER"),
                    help="the two CPUs' names for the estimate's header")
    times.add_argument("--out", metavar="FILE.md", help="write here instead of printing")
    times.set_defaults(func=_stage_times)


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    clock = stages.add_parser("training-clock", help="a study's training jobs by their own clock, as a table",
                              description="Sums each job's trainer timers (seconds_simulation, _updates, "
                                          "_evaluation, _other in its episodes.nc or log.nc) per run and over "
                                          "the runs given: the compute table a study's page embeds.",
                              epilog="example: bubblerep training-clock sac=docs/agents/runs/sac "
                                     "td3=docs/agents/runs/td3")
    clock.add_argument("runs", nargs="+", metavar="NAME=FOLDER", help="a run and its folder (seed*/episodes.nc)")
    clock.add_argument("--out", metavar="FILE.md", help="write the table there (default: print it)")
    clock.set_defaults(func=_training_clock)
    record = stages.add_parser("run-record", help="run a command (the paper run) and write its record as JSON",
                           description="Runs the command after --, shows its output and appends it to the log, "
                                       "and keeps a JSON record as it goes (at every finished job): the command, "
                                       "the commit, and one segment per start (start and end in UTC, wall seconds, "
                                       "the CPU and torch's kernel capability, jobs finished, core-minutes, CPU "
                                       "minutes, exit code), with the run's sums. Run it again on the same record "
                                       "to resume a stopped run (the same commit only; a segment left open was "
                                       "lost with its machine). The exit code is the command's.",
                           epilog="example: bubblerep run-record --out docs/paper_run.json --log logs/paper_run.log "
                                  "-- snakemake --cores 2 all")
    record.add_argument("--out", required=True, metavar="FILE.json", help="the record: created, or resumed")
    record.add_argument("--log", required=True, metavar="FILE.log", help="the command's output, as shown (appended)")
    record.add_argument("--final", metavar="FILE.json",
                    help="once the run has finished (exit 0), copy the record here and the log beside it (FILE.log)")
    record.add_argument("command", nargs=argparse.REMAINDER, help="-- then the command line")
    record.set_defaults(func=_run_record)

    state = stages.add_parser(
        "run-state", help="a stopped run's finished part kept in the repository (save), and put back (restore)",
        description="save: copies what the run finished (results/RUN, figures/RUN, logs/RUN, no output Snakemake "
                    "marks incomplete, the checkpoints of training jobs not yet finished) with Snakemake's record "
                    "of each output and their modification times into runs/RUN/, to commit at a stop. restore: "
                    "puts it back on a fresh clone, so that Snakemake runs only the rest.",
        epilog="example: bubblerep run-state save --run paper   (at a stop; then git add runs/paper)")
    state.add_argument("state_action", choices=("save", "restore"), metavar="save|restore")
    state.add_argument("--run", required=True, metavar="NAME", help="the run's name (run_name)")
    state.add_argument("--root", default=".", metavar="DIR", help="the run's working directory (default: here)")
    state.add_argument("--state", metavar="DIR", help="the state folder (default: ROOT/runs/NAME)")
    state.set_defaults(func=_run_state)

    _register_stage_times(stages)

    cluster = stages.add_parser("cluster-record",
                                help="a run on SLURM: each job's id, state, time, resources asked, used",
                           description="Joins the run's Snakemake log (which job went to which SLURM job, and when), "
                                       "the scheduler's job log (jobcomp/filetxt: state, start, end, granted CPUs, "
                                       "memory, time limit) and the rules' benchmark files (CPU time, peak memory "
                                       "used) into one Markdown table, with the wall time against a local run's.",
                           epilog="example: bubblerep cluster-record --log slurm_run.log --jobcomp "
                                  ".slurm-local/jobcomp.log --logs logs/quick --local-log local_run.log")
    cluster.add_argument("--log", required=True, metavar="FILE.log", help="the cluster run's Snakemake log")
    cluster.add_argument("--jobcomp", required=True, metavar="FILE", help="the scheduler's job log (JobCompLoc)")
    cluster.add_argument("--logs", required=True, metavar="DIR", help="the run's log folder, e.g. logs/quick")
    cluster.add_argument("--local-log", metavar="FILE.log", help="the local run's Snakemake log, for its wall time")
    cluster.add_argument("--out", metavar="FILE.md", help="write here instead of printing")
    cluster.set_defaults(func=_cluster_record)
    _register_page_numbers(stages)


def _register_page_numbers(stages) -> None:
    numbers = stages.add_parser(
        "page-numbers", help="check every number of the results pages against the file it comes from",
        description="Each measured number in the prose of docs/results/*.md (a decimal, a percentage, a ratio, a "
                    "count with a unit) is bound in docs/results/numbers.json to a value of a committed file (the "
                    "page's generated blocks, a file it cites, the config). Checks every binding; with --bind, "
                    "first binds the quotes without one (never rebinding one whose file now disagrees: the prose "
                    "must follow). Exit 1 on any problem.",
        epilog="example: bubblerep page-numbers --bind")
    numbers.add_argument("--bind", action="store_true", help="bind new quotes first, then check")
    numbers.add_argument("--allow-pending", action="store_true",
                         help="with --bind: list a quote no source gives as pending (only to start a ledger)")
    numbers.add_argument("--root", default=".", metavar="DIR", help="the repository (default: here)")
    numbers.set_defaults(func=_page_numbers)
