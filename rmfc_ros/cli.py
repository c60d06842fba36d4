# Copyright 2026 rmfc_ros maintainers
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.
"""The `rmfc` command: run, table, tune (headless or through the ROS stack), score,
replay, plot. A thin layer: argument parsing over rmfc_ros.experiments and rmfc_ros.ros;
choices come from the registries (controllers, trajectories, vehicles).

User mistakes (unknown scenario, bad parameter, missing file) print one line on stderr
and exit with status 2; no traceback.
"""
from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import sys
import time
from pathlib import Path

import numpy as np

from rmfc_ros.core.validation import ConfigError
from rmfc_ros.ros import EXECUTORS


def _check_names(args) -> None:
    """Load what the names refer to before anything flies: a mistake is one line."""
    from rmfc_ros.core.scenario import load_scenario
    from rmfc_ros.core.trajectories import load_trajectory
    from rmfc_ros.core.vehicles import load_vehicle
    for sc in getattr(args, "scenarios", None) or [getattr(args, "scenario", "basic")]:
        load_scenario(sc)
    load_trajectory(args.trajectory)
    load_vehicle(args.vehicle)


def cmd_run(args) -> int:
    from rmfc_ros.core.trajectories import DEFAULT_TRAJECTORY
    from rmfc_ros.core.vehicles import DEFAULT_VEHICLE
    from rmfc_ros.experiments.paper import paper_value
    from rmfc_ros.experiments.runs import RunSpec, fly_headless
    opts = {}
    if args.no_feedforward:
        opts["feedforward"] = False
    if args.estimator:
        opts["estimator_mode"] = args.estimator
    spec = RunSpec(args.scenario, args.controller, draws={} if args.seed is None else {"noise_seed": args.seed},
                   options=opts, vehicle=args.vehicle, trajectory=args.trajectory)
    if args.gains:
        from rmfc_ros.core.control.factory import load_gains
        spec.gains = load_gains(args.controller, args.gains)
    spec.control_options()  # validate before flying
    _check_names(args)
    where = f"vehicle={args.vehicle} trajectory={args.trajectory}"
    if not args.headless:
        return _ros_run(args, opts, where)
    t0 = time.perf_counter()
    r = fly_headless(spec)
    wall = time.perf_counter() - t0
    status = f" DIVERGED at t={r['t_end']:.2f} s" if r["diverged"] else ""
    p_ise, p_isci = paper_value(args.scenario, args.controller) \
        if (args.vehicle, args.trajectory) == (DEFAULT_VEHICLE, DEFAULT_TRAJECTORY) else (None, None)
    print(f"scenario={args.scenario} controller={args.controller} {where} ISE={r['ise']:.6f} m^2 s "
          f"ISCI={r['isci']:.3f} N^2 s (paper: ISE={p_ise}, ISCI={p_isci})"
          f"{status} [{wall:.2f} s wall, headless]")
    return 1 if r["diverged"] else 0


def _ros_run(args, opts, where: str) -> int:
    from rmfc_ros.bag.mcap_io import check_new_bag
    from rmfc_ros.experiments.score import score_bag
    from rmfc_ros.ros.stack import run_processes, run_stack
    bag = Path(args.bag or f"bags/{args.scenario}-{args.controller}-{time.strftime('%Y%m%d-%H%M%S')}")
    check_new_bag(bag)
    run = run_processes if args.processes else run_stack
    r = run(bag, args.scenario, args.controller, opts, args.gains or "",
            noise_seed=-1 if args.seed is None else args.seed, vehicle=args.vehicle,
            trajectory=args.trajectory, params_files=tuple(args.params_file or ()), viz=not args.no_viz)
    if not r["done"]:
        why = f"{r['failed']} failed: {r['error']}" if r.get("failed") else f"stopped at step {r.get('steps')}"
        print(f"rmfc: error: the run did not finish ({why}); {bag} holds what was recorded",
              file=sys.stderr)
        return 1
    s = score_bag(bag)
    print(f"scenario={args.scenario} controller={args.controller} {where} ISE={s['ise']:.6f} m^2 s "
          f"ISCI={s['isci']:.3f} N^2 s bag={bag} [{r['wall_s']:.1f} s wall, lockstep, "
          f"{'processes' if args.processes else 'one process'}]")
    if not s["complete"]:
        print(f"rmfc: error: {bag} is INCOMPLETE: {'; '.join(s['problems'])}", file=sys.stderr)
        return 1
    return 0


def _score_line(r: dict) -> str:
    """One bag's score and, if it is not a complete run, INCOMPLETE with why."""
    line = (f"{r['bag']}: ISE={r['ise']:.6f} m^2 s ISCI={r['isci']:.3f} N^2 s "
            f"({r['samples']} samples, {r['t_end']:.2f} s)")
    extras = []
    if r["foreign_commands"]:
        extras.append(f"{r['foreign_commands']} foreign commands ignored")
    for name, counts in r["rejected"].items():
        extras.append(f"{name} rejected {sum(counts.values())}")
    if r["duplicate_stamps"]:
        extras.append("duplicate stamps " + ", ".join(f"{k} {v}" for k, v in r["duplicate_stamps"].items()))
    if extras:
        line += " [" + "; ".join(extras) + "]"
    if not r["complete"]:
        line += " -- INCOMPLETE: " + "; ".join(r["problems"])
    return line


def cmd_score(args) -> int:
    """Exit 0 only if every bag holds a complete run; 1 if any is INCOMPLETE."""
    from rmfc_ros.experiments.score import score_bag
    rows = [score_bag(b, args.namespace) for b in args.bags]
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        for r in rows:
            print(_score_line(r))
    return 0 if all(r["complete"] for r in rows) else 1


def _init_ros_worker(base_domain: int, counter) -> None:
    """Each table worker flies on its own DDS domain, so parallel runs cannot hear each other."""
    with counter.get_lock():
        i = counter.value
        counter.value += 1
    os.environ["ROS_DOMAIN_ID"] = str((base_domain + 1 + i) % 101)


def cmd_table(args) -> int:
    from tqdm import tqdm

    from rmfc_ros.experiments import table
    from rmfc_ros.experiments.runs import fly_headless, fly_ros, table_runs
    _check_names(args)
    for k in ("runs", "noise_runs"):
        if getattr(args, k) < 1:
            raise ConfigError(f"--{k.replace('_', '-')} must be at least 1, got {getattr(args, k)}")
    if any(not (0.0 <= x < 1.0) for x in args.noise_levels):
        raise ConfigError(f"--noise-levels must be in [0, 1) m/rad, got {args.noise_levels}")
    runs = table_runs(args.scenarios, args.controllers, runs=args.runs, profiles=args.profiles,
                      noise_levels=args.noise_levels, noise_runs=args.noise_runs, seed=args.seed,
                      vehicle=args.vehicle, trajectory=args.trajectory, gains=args.gains)
    out = Path(args.out)
    if not args.headless and out.exists() and any(p.suffix == ".mcap" for p in out.rglob("*.mcap")):
        raise ConfigError(f"{out} already holds bags: give a new --out directory")
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    workers = max(1, min(args.workers, len(runs)))
    results = []
    ctx = mp.get_context("spawn")
    if args.headless:
        pool, fn, jobs = ctx.Pool(workers), fly_headless, runs
    else:
        base = int(os.environ.get("ROS_DOMAIN_ID", "0"))
        pool = ctx.Pool(workers, initializer=_init_ros_worker, initargs=(base, ctx.Value("i", 0)))
        fn, jobs = fly_ros, [(r, out) for r in runs]
    with pool:
        for r in tqdm(pool.imap(fn, jobs), total=len(runs), desc="rmfc table", unit="run", file=sys.stderr):
            results.append(r)
    if not args.headless:
        from rmfc_ros.experiments.plots import plot_bags
        for scen in dict.fromkeys(r["scenario"] for r in results if r["profile"] == "full"):
            first = [r for r in results if r["scenario"] == scen and r["profile"] == "full" and r["run"] == 1]
            plot_bags([r["bag"] for r in first], out / "plots" / scen,
                      labels=[table.label(r["controller"]) for r in first])
    wall = time.perf_counter() - t0
    mode = "headless" if args.headless else "ros-lockstep"
    meta = {"mode": mode, "flights": len(runs), "runs_per_cell": args.runs, "profiles": list(args.profiles),
            "noise_levels": list(args.noise_levels), "noise_runs": args.noise_runs, "seed": args.seed,
            "vehicle": args.vehicle, "trajectory": args.trajectory, "gains": args.gains or "config/gains",
            "wall_s": round(wall, 2), "workers": workers,
            "command": "rmfc " + " ".join(sys.argv[1:])}
    table.write(out, results, f"rmfc_ros table ({mode}) beside the paper's Table 3", meta)
    print((out / "table.md").read_text())
    print(f"{len(runs)} flights in {wall:.1f} s with {workers} workers -> {out}/table.json, {out}/table.md, "
          f"{out}/plots")
    return 0


def cmd_replay(args) -> int:
    import rclpy

    from rmfc_ros.ros.replay import Replayer
    if args.rate < 0:
        raise ConfigError(f"--rate must be >= 0, got {args.rate}")
    rclpy.init()
    node = rclpy.create_node("rmfc_replay")
    try:
        rep = Replayer(node, args.bag, args.topics or None)
        end = time.monotonic() + args.wait
        while time.monotonic() < end and not rep.matched():
            time.sleep(0.05)
        t0 = time.monotonic()
        n = rep.play(args.rate)
        print(f"replayed {n} messages on {len(rep.pubs)} topics in {time.monotonic() - t0:.1f} s")
    except KeyboardInterrupt:
        print("rmfc replay: interrupted", file=sys.stderr)
        return 130
    finally:
        node.destroy_node()
        rclpy.shutdown()
    return 0


def cmd_plot(args) -> int:
    from rmfc_ros.experiments.plots import plot_bags
    drawn = plot_bags(args.bags, args.out)
    print(f"wrote {', '.join(sorted(drawn))} to {args.out}")
    return 0


def cmd_tune(args) -> int:
    import shlex

    import yaml
    from tqdm import tqdm

    from rmfc_ros.core.control.base import TABLE2_K_DI, TABLE2_K_ES, gains_to_dict
    from rmfc_ros.core.control.factory import file_options, gains_path
    from rmfc_ros.experiments.tuning import decode, tune
    for name in ("generations", "population", "workers"):
        if getattr(args, name) < 1:
            raise ConfigError(f"--{name} must be >= 1")
    if args.population < 4:
        raise ConfigError("--population must be >= 4")
    bar = tqdm(total=args.generations, desc=f"tune {args.controller}", unit="gen", file=sys.stderr)
    log_lines = []

    def progress(gen, best):
        log_lines.append(f"generation {gen}: best fitness {best:.6f}")
        bar.update(1)
        bar.set_postfix(best=f"{best:.5f}")
        print(log_lines[-1], file=sys.stderr)

    t0 = time.perf_counter()
    _check_names(args)
    r = tune(args.controller, args.generations, args.population, args.seed, args.workers,
             duration=args.duration, progress=progress, vehicle=args.vehicle, trajectory=args.trajectory,
             scenarios=tuple(args.scenarios), seeds=tuple(range(1, args.seeds + 1)))
    bar.close()
    wall = time.perf_counter() - t0
    gains = decode(args.controller, r["best"])
    out = Path(args.out) if args.out else gains_path(args.controller)
    data = gains_to_dict(gains)
    protocol = "the paper's protocol" if list(args.scenarios) == ["basic"] else "the robust protocol"
    header = [f"# {args.controller} gains tuned by {protocol} (GA, fitness eq. 35 over "
              f"{', '.join(args.scenarios)}; noise seeds 1-{args.seeds}; vehicle {args.vehicle}, "
              f"trajectory {args.trajectory})",
              f"# command: rmfc {' '.join(shlex.quote(a) for a in sys.argv[1:])}",
              f"# seed {args.seed}, {args.generations} generations x {args.population}, "
              f"{f'{args.duration:g} s' if args.duration else 'the trajectory'}'s horizon, {wall:.0f} s wall on "
              f"{args.workers} workers",
              f"# best fitness per generation: {', '.join(f'{h:.6f}' for h in r['history'])}"]
    if args.controller == "rmfc":
        rel = [abs(a / b - 1) for a, b in zip(list(gains.K_ES) + list(gains.K_DI), TABLE2_K_ES + TABLE2_K_DI)]
        header.append(f"# distance from Table 2: mean |relative difference| {np.mean(rel):.1%}, max {max(rel):.1%}")
    out.parent.mkdir(parents=True, exist_ok=True)
    doc = {args.controller: data}
    options = dict(file_options(args.controller))      # the law's own settings stay with its gains
    if options:
        doc["options"] = options
    out.write_text("\n".join(header) + "\n" + yaml.safe_dump(doc, default_flow_style=None, sort_keys=False))
    print(f"best fitness {r['fitness']:.6f} after {args.generations} generations ({wall:.0f} s) -> {out}")
    return 0


def cmd_sweep(args) -> int:
    """A Monte Carlo sweep on the batched core, chunks as Dask tasks; resumes from DIR."""
    from tqdm import tqdm

    from rmfc_ros.experiments.sweep import load_spec, plan, run_sweep
    spec = load_spec(args.spec)
    if args.workers < 1:
        raise ConfigError("--workers must be >= 1")
    out = Path(args.out)
    total = len(plan(spec))
    done = len(list((out / "chunks").glob("*.parquet"))) if (out / "chunks").is_dir() else 0
    with tqdm(total=total, initial=min(done, total), desc="rmfc sweep", unit="chunk", file=sys.stderr) as bar:
        r = run_sweep(spec, out, args.workers, args.scheduler, progress=bar.update)
    print(f"{r['flights']} flights in {r['chunks']} chunks ({r['run']} flown now, {r['skipped']} already on disk) "
          f"in {r['wall_s']:.1f} s -> {out}/flights.parquet, {out}/summary.csv")
    return 0


def cmd_list(args) -> int:
    """Print every registered name, by kind: what --controller, --trajectory, --vehicle
    and a scenario's disturbance keys accept."""
    from rmfc_ros.core import disturbances
    from rmfc_ros.core.control.factory import controllers
    from rmfc_ros.core.scenario import available_scenarios
    from rmfc_ros.core.trajectories import available_trajectories
    from rmfc_ros.core.vehicles import available_vehicles, load_vehicle
    kinds = {"controllers": lambda: [f"{n:10s} {s.label:8s} {s.reference}" for n, s in controllers().items()],
             "trajectories": available_trajectories,
             "vehicles": lambda: [f"{n:10s} {load_vehicle(n).source}" for n in available_vehicles()],
             "disturbances": lambda: sorted(disturbances.registry()),
             "scenarios": available_scenarios}
    for kind in ([args.kind] if args.kind else kinds):
        print(f"{kind}:")
        for line in kinds[kind]():
            print(f"  {line}")
    return 0


EXECUTOR_HELP = ("rclpy executor of the nodes: events (EventsExecutor, the default) or single "
                 "(SingleThreadedExecutor); sets RMFC_EXECUTOR. Results are the same, speed is not")


def _flight_args(p, controller_default: str | None = "rmfc") -> None:
    """--controller, --vehicle, --trajectory, each with the registry's names."""
    from rmfc_ros.core.control.factory import controllers
    from rmfc_ros.core.trajectories import DEFAULT_TRAJECTORY, available_trajectories
    from rmfc_ros.core.vehicles import DEFAULT_VEHICLE, available_vehicles
    if controller_default is not None:
        p.add_argument("--controller", default=controller_default, choices=list(controllers()))
    p.add_argument("--vehicle", default=DEFAULT_VEHICLE,
                   help=f"{' | '.join(available_vehicles())} or a vehicle YAML (default {DEFAULT_VEHICLE})")
    p.add_argument("--trajectory", default=DEFAULT_TRAJECTORY,
                   help=f"{' | '.join(available_trajectories())} or a .yaml / .csv file "
                        f"(default {DEFAULT_TRAJECTORY})")


def build_parser() -> argparse.ArgumentParser:
    from rmfc_ros.core.control.factory import controllers
    from rmfc_ros.experiments.runs import (DEFAULT_RUNS, DEFAULT_SEED, NOISE_LEVELS, NOISE_RUNS, PROFILES,
                                           TABLE_SCENARIOS)
    p = argparse.ArgumentParser(prog="rmfc", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="fly one scenario with one controller and print ISE/ISCI")
    r.add_argument("--scenario", default="basic")
    _flight_args(r)
    r.add_argument("--headless", action="store_true", help="the core loop without ROS (no bag)")
    r.add_argument("--processes", action="store_true", help="each node its own OS process")
    r.add_argument("--bag", default=None, help="output bag directory (default bags/<scenario>-<controller>-<time>)")
    r.add_argument("--seed", type=int, default=None, help="noise seed (default: the scenario's)")
    r.add_argument("--gains", default=None, help="gains YAML (default config/gains/<controller>.yaml)")
    r.add_argument("--estimator", default=None, help="aligned|literal (rmfc), mfc|mfc_literal (mfc)")
    r.add_argument("--no-feedforward", action="store_true", help="eq. 31 as printed (no chi_r'')")
    r.add_argument("--executor", choices=EXECUTORS, default=None, help=EXECUTOR_HELP)
    r.add_argument("--no-viz", action="store_true", help="without viz_node (TF, paths, markers: 1.3x a lockstep step)")
    r.add_argument("--params-file", action="append", help="a ROS params file (keyed /**) every node "
                   "reads, under the run's own flags; repeatable")
    r.set_defaults(func=cmd_run)
    sw = sub.add_parser("sweep", help="Monte Carlo flights on the batched core (Dask), resumable")
    sw.add_argument("spec", help="sweep spec YAML (rmfc_ros/experiments/sweep.py)")
    sw.add_argument("--out", required=True, help="output directory (a killed sweep resumes from it)")
    sw.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="local Dask worker processes")
    sw.add_argument("--scheduler", default=None, help="tcp://HOST:PORT of a running Dask scheduler")
    sw.set_defaults(func=cmd_sweep)
    ls = sub.add_parser("list", help="the registered controllers, trajectories, vehicles, disturbances, scenarios")
    ls.add_argument("kind", nargs="?", choices=("controllers", "trajectories", "vehicles", "disturbances",
                                                "scenarios"))
    ls.set_defaults(func=cmd_list)
    sc = sub.add_parser("score", help="ISE/ISCI from bags alone")
    sc.add_argument("bags", nargs="+")
    sc.add_argument("--json", action="store_true")
    sc.add_argument("--namespace", default="", help="vehicle namespace of the topics")
    sc.set_defaults(func=cmd_score)
    rp = sub.add_parser("replay", help="republish a bag on its topics (sim-time clock)")
    rp.add_argument("bag")
    rp.add_argument("--rate", type=float, default=1.0, help="sim time / wall time; 0 = as fast as acknowledged")
    rp.add_argument("--topics", nargs="*", help="only these topics (default: all)")
    rp.add_argument("--wait", type=float, default=2.0, help="wall time to wait for subscribers [s]")
    rp.set_defaults(func=cmd_replay)
    pl = sub.add_parser("plot", help="Figure 3/4 style PNGs from bags alone")
    pl.add_argument("bags", nargs="+")
    pl.add_argument("--out", required=True)
    pl.set_defaults(func=cmd_plot)
    tu = sub.add_parser("tune", help="genetic-algorithm tuning on the basic scenario (eq. 35)")
    tu.add_argument("--controller", required=True, choices=list(controllers()))
    _flight_args(tu, None)
    tu.add_argument("--generations", type=int, default=12)
    tu.add_argument("--population", type=int, default=24)
    tu.add_argument("--seed", type=int, default=1)
    tu.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    tu.add_argument("--duration", type=float, default=None, help="flight horizon [s] (default: the trajectory's)")
    tu.add_argument("--scenarios", nargs="+", default=["basic"], help="the fitness is the mean over these "
                    "(default basic, the paper's protocol)")
    tu.add_argument("--seeds", type=int, default=1, help="noise seeds 1..N of each random scenario")
    tu.add_argument("--out", default=None, help="gains YAML (default config/gains/<controller>.yaml)")
    tu.set_defaults(func=cmd_tune)
    t = sub.add_parser("table", help="every scenario x controller beside the paper's Table 3")
    t.add_argument("--out", required=True)
    t.add_argument("--headless", action="store_true")
    t.add_argument("--runs", type=int, default=DEFAULT_RUNS,
                   help=f"paired flights per cell (noise seed, mass and inertia drawn; default {DEFAULT_RUNS})")
    t.add_argument("--seed", type=int, default=DEFAULT_SEED, help="seed of the drawn mass and inertia")
    t.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    t.add_argument("--profiles", nargs="+", default=list(PROFILES), choices=PROFILES,
                   help="full: chi_r'' feed-forward; as printed: eq. 31 without it, R-MFC with literal eq. 8")
    t.add_argument("--noise-levels", nargs="*", type=float, default=list(NOISE_LEVELS),
                   help="Nc of the noise curve (basic scenario); none: no curve")
    t.add_argument("--noise-runs", type=int, default=NOISE_RUNS, help="flights per controller and Nc")
    t.add_argument("--gains", default=None, help="a directory of <controller>.yaml gains files, e.g. "
                   "config/gains/robust (default: config/gains, the paper's protocol)")
    t.add_argument("--scenarios", nargs="+", default=list(TABLE_SCENARIOS))
    t.add_argument("--controllers", nargs="+", default=list(controllers()), choices=list(controllers()))
    _flight_args(t, None)
    t.add_argument("--executor", choices=EXECUTORS, default=None, help=EXECUTOR_HELP)
    t.set_defaults(func=cmd_table)
    return p


def main(argv=None) -> int:
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    args = build_parser().parse_args(argv)
    if getattr(args, "executor", None):
        os.environ["RMFC_EXECUTOR"] = args.executor   # this process, its workers and node processes
    try:
        return args.func(args)
    except ConfigError as e:
        print(f"rmfc: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("rmfc: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
