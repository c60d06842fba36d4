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
"""The `rmfc` command: run, table, tune, sweep (headless or through the ROS stack), score,
replay, plot, list. Argument parsing and printing only: each command turns its arguments
into a Flight (or a table or sweep spec) and calls rmfc_ros.experiments; choices come
from the registries (controllers, trajectories, vehicles). The headless and offline
commands run without ROS: what needs rclpy is imported where it is used.

User mistakes (unknown scenario, bad parameter, missing file) print one line on stderr
and exit with status 2; no traceback.
"""
from __future__ import annotations

import argparse
import json
import logging
import os
import signal
import sys
import time
from pathlib import Path

from rmfc_ros.bag.mcap_io import bags_under, check_new_bag
from rmfc_ros.core.control.factory import controllers
from rmfc_ros.core.flight import Flight
from rmfc_ros.core.flight_args import EXTERNAL, EXTERNAL_WAIT, MODES
from rmfc_ros.core.flight_args import FLIGHT_DEFAULTS as D
from rmfc_ros.core.flight_args import FLIGHT_HELP as H
from rmfc_ros.core.scenario import available_scenarios
from rmfc_ros.core.trajectories import DEFAULT_TRAJECTORY, available_trajectories
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import DEFAULT_VEHICLE, PLANTS, available_vehicles, load_vehicle
from rmfc_ros.experiments import conformance as cf
from rmfc_ros.experiments import single
from rmfc_ros.experiments.runs import DEFAULT_RUNS, DEFAULT_SEED, NOISE_LEVELS, NOISE_RUNS, PROFILES, TABLE_SCENARIOS
from rmfc_ros.experiments.score import score_bag, score_line, score_vehicles
from rmfc_ros.ros import EXECUTORS, Terminated, default_environment
from rmfc_ros.stack.dependencies import missing_experiments
from rmfc_ros.stack.registries import REGISTRIES


def _experiments(command: str) -> None:
    """The study and plot commands need the experiments extra; without it, one line."""
    missing = missing_experiments()
    if missing:
        raise ConfigError(f"rmfc {command} needs {', '.join(missing)}: pip install 'rmfc_ros[experiments]' "
                          "(the nodes and rmfc run/score/replay/list do not)")


def flight_of(args, **extra) -> Flight:
    """The Flight of a command's --scenario, --controller, --vehicle, --trajectory, ..."""
    opts = {}
    if getattr(args, "no_feedforward", False):
        opts["feedforward"] = False
    if getattr(args, "estimator", None):
        opts["estimator_mode"] = args.estimator
    seed = args.seed if args.command == "run" else None     # table's and tune's --seed draw, not noise
    fields = dict(scenario=getattr(args, "scenario", D["scenario"]),
                  controller=getattr(args, "controller", D["controller"]),
                  vehicle=args.vehicle or "", plant=args.plant, trajectory=args.trajectory, options=opts,
                  noise_seed=-1 if seed is None else seed, viz=not getattr(args, "no_viz", False),
                  mode=getattr(args, "mode", D["mode"]), realtime_priority=getattr(args, "realtime_priority", 0))
    return Flight(**{**fields, **extra})


def cmd_run(args) -> int:
    external = {"controller": EXTERNAL} if args.external_controller else {}
    if external and args.headless:
        raise ConfigError("--external-controller flies through ROS: not with --headless")
    flight = flight_of(args, gains_file=args.gains or "", duration=args.duration, **external)
    if args.gains:
        flight.gains()      # a bad file is refused before anything flies
    where = f"scenario={flight.scenario} controller={flight.controller} vehicle={flight.vehicle} " \
            f"trajectory={flight.trajectory}"
    if args.headless:
        if flight.mode != "lockstep" or flight.realtime_priority:
            raise ConfigError("--mode realtime and --realtime-priority fly through ROS: not with --headless")
        r = single.headless_run(flight)
        status = f" DIVERGED at t={r['t_end']:.2f} s" if r["diverged"] else ""
        paper = f" (paper: ISE={r['paper_ise']}, ISCI={r['paper_isci']})" if r["paper_ise"] is not None else ""
        print(f"{where} ISE={r['ise']:.6f} m^2 s ISCI={r['isci']:.3f} N^2 s{paper}{status} "
              f"[{r['wall_s']:.2f} s wall, headless]")
        return 1 if r["diverged"] else 0
    from rmfc_ros.experiments import ros_route  # deferred: `run --headless` runs without ROS
    bag = Path(args.bag) if args.bag else ros_route.default_bag(flight)
    if flight.external:
        print(f"rmfc: waiting up to {EXTERNAL_WAIT:g} s for your controller: one node subscribing odom and "
              "reference, publishing cmd_wrench stamped with each odom's stamp (docs/controller-contract.md)",
              file=sys.stderr, flush=True)
    got = ros_route.fly_one(flight, bag, args.processes, tuple(args.params_file or ()))
    r, s = got["run"], got["score"]
    if s is None:
        why = f"{r['failed']} failed: {r['error']}" if r.get("failed") else f"stopped at step {r.get('steps')}"
        print(f"rmfc: error: the run did not finish ({why}); {bag} holds what was recorded", file=sys.stderr)
        return 1
    print(f"{where} ISE={s['ise']:.6f} m^2 s ISCI={s['isci']:.3f} N^2 s bag={bag} [{r['wall_s']:.1f} s wall, "
          f"{flight.mode}, {'processes' if args.processes else 'one process'}]")
    if not s["complete"]:
        print(f"rmfc: error: {bag} is INCOMPLETE: {'; '.join(s['problems'])}", file=sys.stderr)
        return 1
    if s["lost"]:
        print(f"rmfc: the law lost the flight: {'; '.join(s['lost'])}", file=sys.stderr)
        return 1
    return 0


def cmd_check(args) -> int:
    """Exit 0 only if every flight of the battery flew complete with no contract breach."""
    command = args.command_line[1:] if args.command_line[:1] == ["--"] else args.command_line
    if not command:
        raise ConfigError("no controller to check: rmfc check [OPTIONS] -- COMMAND (e.g. -- python my_node.py)")
    out = Path(args.out or f"bags/check-{time.strftime('%Y%m%d-%H%M%S')}")
    check_new_bag(out)
    out.mkdir(parents=True, exist_ok=True)
    names, modes = args.flights, args.modes
    load_vehicle(args.vehicle or DEFAULT_VEHICLE)       # a bad name is refused before anything starts
    print(f"rmfc check: {' '.join(command)}: {len(names) * len(modes)} flights ({', '.join(names)}; "
          f"{', '.join(modes)}), bags in {out}", flush=True)
    scores, broke = cf.built_in_scores(names, out, args.vehicle or ""), 0
    for name in names:
        for mode in modes:
            got = cf.fly_checked(command, name, mode, out, args.vehicle or "", args.realtime_priority, args.timeout)
            s = got.score
            beside = ", ".join(f"{law} {ise:.6f}" for law, ise in scores[name].items())
            late = f", {s['deadline_misses']} periods late" if s and mode == "realtime" else ""
            flown = f"ISE={s['ise']:.6f} m^2 s ISCI={s['isci']:.3f} N^2 s{late}" if s else "no score"
            verdict = "conforms" if not got.findings else f"{len(got.findings)} finding(s)"
            print(f"{name} {mode}: {flown} (built-in ISE: {beside}): {verdict}", flush=True)
            for f in got.findings:
                print(f"  - {f.line()}", flush=True)
            broke += bool(got.findings)
    total = len(names) * len(modes)
    print(f"rmfc check: {'every flight conforms' if not broke else f'{broke} of {total} flights broke the contract'}"
          f" (bags and the controller's logs in {out})")
    return 1 if broke else 0


def _bags(paths) -> list:
    """The bags the paths name: each a bag, or a fleet's directory of them (bags_under)."""
    return [b for path in paths for b in bags_under(path)]


def cmd_score(args) -> int:
    """Exit 0 only if every bag holds a complete run its law did not lose; 1 if any is
    INCOMPLETE or LOST."""
    bags = _bags(args.bags)
    rows = ([{**score_bag(b, args.namespace), "namespace": args.namespace} for b in bags] if args.namespace
            else [r for b in bags for r in score_vehicles(b)])
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        for r in rows:
            print(score_line(r))
    return 0 if all(r["complete"] and not r["lost"] for r in rows) else 1


def cmd_table(args) -> int:
    _experiments("table")
    from tqdm import tqdm
    from tqdm.contrib.logging import logging_redirect_tqdm

    from rmfc_ros.experiments.table_run import TableSpec, run_table  # deferred: needs the experiments extra
    if args.headless and args.ros_all:
        raise ConfigError("--headless and --ros-all: choose one")
    route = "headless" if args.headless else "ros" if args.ros_all else "protocol"
    spec = TableSpec(scenarios=tuple(args.scenarios), controllers=tuple(args.controllers), runs=args.runs,
                     profiles=tuple(args.profiles), noise_levels=tuple(args.noise_levels),
                     noise_runs=args.noise_runs, seed=args.seed, base=flight_of(args, duration=args.duration),
                     gains=args.gains,
                     route=route)
    out = Path(args.out)
    bars = {}

    def on_plan(todo):
        n_h, n_r = len(todo["headless"]), len(todo["ros"])
        done = len(spec.headless_flights) + len(spec.ros_flights) - n_h - n_r
        print(f"rmfc table: {n_h} flights on the batched core, {n_r} through ROS (about "
              f"{todo['bag_mb']:.0f} MB of bags in {out})" + (f"; {done} done by an earlier run" if done else ""),
              file=sys.stderr)
        bars.update(totals={"headless": n_h, "ros": n_r})

    def progress(route, n):
        # a bar per route, from its first flight, with its own rate and ETA: a ROS flight
        # takes about 1,000x a batched one
        if route not in bars:
            bars[route] = tqdm(total=bars["totals"][route], unit="flight", file=sys.stderr,
                               desc="through ROS" if route == "ros" else "batched core" if spec.base.plant == "paper"
                               else f"headless, {spec.base.plant}")
        bars[route].update(n)
        if bars[route].n >= bars[route].total:
            bars[route].close()
    try:
        # the table's warnings (a retried flight) print through the bars instead of across them
        with logging_redirect_tqdm(loggers=[logging.getLogger("rmfc_ros")]):
            r = run_table(spec, out, args.workers, progress=progress, command="rmfc " + " ".join(sys.argv[1:]),
                          on_plan=on_plan)
    finally:
        for route in ("headless", "ros"):
            if route in bars:
                bars[route].close()
    print((out / "table.md").read_text())
    m = r["meta"]
    print(f"{m['flights']} flights in {m['wall_s']:.1f} s with {m['workers']} workers -> {out}/table.json, "
          f"{out}/table.md, {out}/plots")
    return 0


def cmd_replay(args) -> int:
    import rclpy  # deferred: the offline commands run without ROS

    from rmfc_ros.ros.replay import Replayer  # deferred: as rclpy
    if args.rate < 0:
        raise ConfigError(f"--rate must be >= 0, got {args.rate}")
    rclpy.init()
    node = rclpy.create_node("rmfc_replay")
    try:
        bags = _bags([args.bag])
        rep = Replayer(node, bags, args.topics or None)
        end = time.monotonic() + args.wait
        while time.monotonic() < end and not rep.matched():
            time.sleep(0.05)
        t0 = time.monotonic()
        n = rep.play(args.rate)
        fleet = f" of {len(bags)} vehicles' bags" if len(bags) > 1 else ""
        print(f"replayed {n} messages on {len(rep.pubs)} topics{fleet} in {time.monotonic() - t0:.1f} s")
    except KeyboardInterrupt as e:
        print(f"rmfc replay: {'terminated (SIGTERM)' if isinstance(e, Terminated) else 'interrupted'}", file=sys.stderr)
        return 143 if isinstance(e, Terminated) else 130
    finally:
        node.destroy_node()
        rclpy.shutdown()
    return 0


def cmd_plot(args) -> int:
    _experiments("plot")
    from rmfc_ros.experiments.plots import plot_bags  # deferred: needs the experiments extra
    drawn = plot_bags(_bags(args.bags), args.out, animated=args.animate)
    print(f"wrote {', '.join(sorted(drawn))} to {args.out}")
    return 0


def cmd_tune(args) -> int:
    _experiments("tune")
    from tqdm import tqdm

    from rmfc_ros.experiments.tuning import gains_document, tune  # deferred: needs the experiments extra
    for name in ("generations", "population", "workers", "seeds"):
        if getattr(args, name) < 1:
            raise ConfigError(f"--{name} must be >= 1")
    if args.population < 4:
        raise ConfigError("--population must be >= 4")
    flight = flight_of(args, duration=args.duration or 0.0, gains_file=args.gains or "")
    for s in args.scenarios:
        flight.replace(scenario=s)
    out = Path(args.out) if args.out else Path("tuned") / f"{args.controller}.yaml"
    if out.exists() and not args.overwrite:     # hours of tuning must not replace a file by surprise
        raise ConfigError(f"{out} exists: give another --out, or --overwrite to replace it")
    bar = tqdm(total=args.generations, desc=f"tune {args.controller}", unit="gen", file=sys.stderr)

    def progress(gen, best):        # the bar is the log: a line beside it would print each generation twice
        bar.set_postfix(best=f"{best:.3g}", refresh=False)
        bar.update(1)

    t0 = time.perf_counter()
    r = tune(flight, args.generations, args.population, args.seed, args.workers, progress=progress,
             scenarios=tuple(args.scenarios), seeds=tuple(range(1, args.seeds + 1)))
    bar.close()
    wall = time.perf_counter() - t0
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(gains_document(flight, r, sys.argv[1:], args.scenarios, args.seeds, args.generations,
                                  args.population, args.seed, args.workers, wall))
    print(f"best fitness {r['fitness']:.6f} after {args.generations} generations ({wall:.0f} s) -> {out}")
    return 0


def cmd_sweep(args) -> int:
    """A Monte Carlo sweep on the batched core, chunks as Dask tasks; resumes from DIR."""
    _experiments("sweep")
    from tqdm import tqdm

    from rmfc_ros.experiments.sweep import load_spec, plan, run_sweep  # deferred: needs the experiments extra
    spec = load_spec(args.spec)
    if args.workers < 1:
        raise ConfigError("--workers must be >= 1")
    out = Path(args.out)
    total = len(plan(spec))
    done = len(list((out / "chunks").glob("*.parquet"))) if (out / "chunks").is_dir() else 0
    with tqdm(total=total, initial=min(done, total), desc="rmfc sweep", unit="chunk", file=sys.stderr) as bar:
        r = run_sweep(spec, out, args.workers, args.scheduler, progress=bar.update)
    print(f"{r['flights']} flights in {r['chunks']} chunks ({r['run']} flown now, {r['skipped']} already on disk, "
          f"{len(r['retried'])} flown again after an infrastructure failure) in {r['wall_s']:.1f} s -> "
          f"{out}/flights.parquet, {out}/summary.csv")
    return 0


def cmd_list(args) -> int:
    """Print every registered name, by kind, with a line about each (stack.registries):
    what --controller, --trajectory, --vehicle, --scenario, --plant and a scenario's
    disturbance keys accept, and the nodes `ros2 run` starts."""
    for kind in ([args.kind] if args.kind else REGISTRIES):
        reg = REGISTRIES[kind]
        entries = reg.entries()          # checked before a line is printed: a broken file is one line
        print(f"{kind}:")
        for name, entry in entries.items():
            print(f"  {name:16s} {reg.line(name, entry)}".rstrip())
    return 0


SCENARIO_HELP = f"{H['scenario']}; names: {' | '.join(available_scenarios())} (default {D['scenario']})"
WORKERS_HELP = "worker processes (default: the number of CPUs)"
EXECUTOR_HELP = ("rclpy executor of the nodes: events (EventsExecutor, the default) or single "
                 "(SingleThreadedExecutor); sets RMFC_EXECUTOR. Results are the same, speed is not")


DURATION_HELP = f"{H['duration']} (default {D['duration']:g})"


def _flight_args(p, controller_default: str | None = D["controller"]) -> None:
    """--controller, --vehicle, --trajectory, each with the registry's names."""
    if controller_default is not None:
        p.add_argument("--controller", default=controller_default, choices=list(controllers()),
                       help=f"the control law, one of rmfc list's (default {controller_default})")
    p.add_argument("--plant", default=D["plant"], choices=list(PLANTS),
                   help=f"{H['plant']} (default {D['plant']})")
    p.add_argument("--vehicle", default=None,
                   help=f"{H['vehicle']}; names: {' | '.join(available_vehicles())}; RotorPy's: "
                        f"{PLANTS['rotorpy']} | hummingbird")
    p.add_argument("--trajectory", default=DEFAULT_TRAJECTORY,
                   help=f"{H['trajectory']}; names: {' | '.join(available_trajectories())} (default "
                        f"{D['trajectory']})")


def _run_parser(sub) -> None:
    r = sub.add_parser("run", help="fly one scenario with one controller and print ISE/ISCI")
    r.add_argument("--scenario", default=D["scenario"], help=SCENARIO_HELP)
    _flight_args(r)
    r.add_argument("--duration", type=float, default=0.0, help=DURATION_HELP)
    r.add_argument("--headless", action="store_true", help="the core loop without ROS (no bag)")
    r.add_argument("--processes", action="store_true", help="each node its own OS process")
    r.add_argument("--bag", default=None, help="output bag directory (default bags/<scenario>-<controller>-<time>)")
    r.add_argument("--seed", type=int, default=None, help="noise seed (default: the scenario's)")
    r.add_argument("--gains", default=None, help=H["gains_file"].replace("empty =", "default:"))
    r.add_argument("--estimator", default=None, help="aligned|literal (rmfc), mfc|mfc_literal (mfc)")
    r.add_argument("--no-feedforward", action="store_true", help="eq. 31 as printed (no chi_r'')")
    r.add_argument("--mode", choices=MODES, default=D["mode"], help=f"{H['mode']} (default {D['mode']})")
    r.add_argument("--realtime-priority", type=int, default=D["realtime_priority"], metavar="N",
                   help=f"{H['realtime_priority']} (default {D['realtime_priority']}). Refused by the OS: one line, "
                   "and the run goes on")
    r.add_argument("--external-controller", action="store_true",
                   help="your own controller node commands the vehicle: everything else starts and waits for it "
                   "(docs/controller-contract.md)")
    r.add_argument("--executor", choices=EXECUTORS, default=None, help=EXECUTOR_HELP)
    r.add_argument("--no-viz", action="store_true", help="without viz_node (TF, paths, markers: 1.3x a lockstep step)")
    r.add_argument("--params-file", action="append", help="a ROS params file (keyed /**) every node "
                   "reads, under the run's own flags; repeatable")
    r.set_defaults(func=cmd_run)


def _check_parser(sub) -> None:
    ch = sub.add_parser("check", help="fly the stack around your own controller node (the command after --) and "
                        "report every breach of the node contract (docs/controller-contract.md)")
    ch.add_argument("--flights", nargs="+", default=list(cf.BATTERY), choices=list(cf.BATTERY),
                    help="the battery's flights (default: all)")
    ch.add_argument("--modes", nargs="+", default=list(MODES), choices=MODES,
                    help="time modes (default: both)")
    ch.add_argument("--vehicle", default=None, help=f"vehicle name or YAML (default {DEFAULT_VEHICLE})")
    ch.add_argument("--realtime-priority", type=int, default=cf.CHECK_PRIORITY, metavar="N",
                    help="SCHED_FIFO priority of the realtime flights' plant, your node just below (default "
                    f"{cf.CHECK_PRIORITY}: a busy machine does not make your node late; 0: normal scheduling)")
    ch.add_argument("--timeout", type=float, default=None, help="wall seconds a flight may take (default: 60 s "
                    "plus 5 times its duration); a lockstep flight waits for every command until then")
    ch.add_argument("--out", default=None, help="directory for the bags and logs (new; default bags/check-<time>)")
    ch.add_argument("command_line", nargs=argparse.REMAINDER, metavar="-- COMMAND",
                    help="the command that starts your controller node")
    ch.set_defaults(func=cmd_check)


def _offline_parsers(sub) -> None:
    ls = sub.add_parser("list", help=f"what is registered: {', '.join(REGISTRIES)}")
    ls.add_argument("kind", nargs="?", choices=list(REGISTRIES), help="only this registry (default: all); "
                    + "; ".join(f"{k}: {r.what}" for k, r in REGISTRIES.items()))
    ls.set_defaults(func=cmd_list)
    sc = sub.add_parser("score", help="ISE/ISCI from bags alone")
    sc.add_argument("bags", nargs="+", help="bag directories (or .mcap files) recorded by recorder_node, or a "
                    "fleet's directory of them; every vehicle in a bag is scored")
    sc.add_argument("--json", action="store_true", help="one JSON object per bag instead of a line")
    sc.add_argument("--namespace", default="", help="only this vehicle's topics (default: every vehicle found)")
    sc.set_defaults(func=cmd_score)
    rp = sub.add_parser("replay", help="republish a bag, or a fleet's bags as one flight, on its topics "
                        "(sim-time clock)")
    rp.add_argument("bag", help="a bag directory (or .mcap file), or a fleet's directory of them")
    rp.add_argument("--rate", type=float, default=1.0, help="sim time / wall time; 0 = as fast as acknowledged")
    rp.add_argument("--topics", nargs="*", help="only these topics (default: all)")
    rp.add_argument("--wait", type=float, default=2.0, help="wall time to wait for subscribers [s]")
    rp.set_defaults(func=cmd_replay)
    pl = sub.add_parser("plot", help="Figure 3/4 style PNGs, 3D path, attitude and the layout's panes from bags "
                        "alone")
    pl.add_argument("bags", nargs="+", help="bag directories (or .mcap files), or a fleet's directory of them; "
                    "a line per vehicle")
    pl.add_argument("--out", required=True, help="directory for the PNGs")
    pl.add_argument("--animate", action="store_true", help="also a GIF of each vehicle's flight (flight_<name>.gif, "
                    "a frame every 0.25 s of sim time)")
    pl.set_defaults(func=cmd_plot)


def _study_parsers(sub) -> None:
    sw = sub.add_parser("sweep", help="Monte Carlo flights on the batched core (Dask), resumable")
    sw.add_argument("spec", help="sweep spec YAML (rmfc_ros/experiments/sweep.py)")
    sw.add_argument("--out", required=True, help="output directory (a killed sweep resumes from it)")
    sw.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="local Dask worker processes")
    sw.add_argument("--scheduler", default=None, help="tcp://HOST:PORT of a running Dask scheduler")
    sw.set_defaults(func=cmd_sweep)
    tu = sub.add_parser("tune", help="genetic-algorithm tuning on the basic scenario (eq. 35)")
    tu.add_argument("--controller", required=True, choices=list(controllers()), help="the law whose gains to tune")
    _flight_args(tu, None)
    tu.add_argument("--generations", type=int, default=12, help="GA generations (default 12)")
    tu.add_argument("--population", type=int, default=24, help="individuals per generation (default 24)")
    tu.add_argument("--seed", type=int, default=1, help="seed of the GA's random draws (default 1)")
    tu.add_argument("--workers", type=int, default=os.cpu_count() or 1, help=WORKERS_HELP)
    tu.add_argument("--duration", type=float, default=None, help="flight horizon [s] (default: the trajectory's)")
    tu.add_argument("--gains", default=None, help="gains YAML the search starts from, its options kept (default: "
                    "the vehicle's, else config/gains/<controller>.yaml)")
    tu.add_argument("--scenarios", nargs="+", default=[D["scenario"]], help="the fitness is the mean over these "
                    "(default basic, the paper's protocol)")
    tu.add_argument("--seeds", type=int, default=1, help="noise seeds 1..N of each random scenario")
    tu.add_argument("--out", default=None, help="gains YAML to write (default tuned/<controller>.yaml); "
                    "an existing file is kept unless --overwrite")
    tu.add_argument("--overwrite", action="store_true", help="replace --out if it exists (config/gains/ "
                    "holds the shipped gains)")
    tu.set_defaults(func=cmd_tune)
    t = sub.add_parser("table", help="every scenario x controller beside the paper's Table 3")
    t.add_argument("--out", required=True, help="output directory (a killed table resumes from it)")
    t.add_argument("--headless", action="store_true", help="the batched core alone: no bags")
    t.add_argument("--ros-all", action="store_true", help="every flight through the ROS nodes (about 1.5 h); "
                   "default: the statistics on the batched core, run 1 of every cell through ROS")
    t.add_argument("--runs", type=int, default=DEFAULT_RUNS,
                   help=f"paired flights per cell (noise seed, mass and inertia drawn; default {DEFAULT_RUNS})")
    t.add_argument("--seed", type=int, default=DEFAULT_SEED, help="seed of the drawn mass and inertia")
    t.add_argument("--workers", type=int, default=os.cpu_count() or 1, help=WORKERS_HELP)
    t.add_argument("--profiles", nargs="+", default=list(PROFILES), choices=PROFILES,
                   help="full: chi_r'' feed-forward; as printed: eq. 31 without it, R-MFC with literal eq. 8")
    t.add_argument("--noise-levels", nargs="*", type=float, default=list(NOISE_LEVELS),
                   help="Nc of the noise curve (basic scenario); none: no curve")
    t.add_argument("--noise-runs", type=int, default=NOISE_RUNS, help="flights per controller and Nc")
    t.add_argument("--gains", default=None, help="a directory of <controller>.yaml gains files, e.g. "
                   "config/gains/paper, the paper's protocol (default: each flight's, its vehicle's)")
    t.add_argument("--scenarios", nargs="+", default=list(TABLE_SCENARIOS),
                   help=f"the table's rows (default {' '.join(TABLE_SCENARIOS)})")
    t.add_argument("--controllers", nargs="+", default=list(controllers()), choices=list(controllers()),
                   help="the laws flown (default: every registered one)")
    _flight_args(t, None)
    t.add_argument("--duration", type=float, default=0.0, help=DURATION_HELP + "; Table 3 is beside a cell only "
                   "over the whole square")
    t.add_argument("--executor", choices=EXECUTORS, default=None, help=EXECUTOR_HELP)
    t.set_defaults(func=cmd_table)


class _Parser(argparse.ArgumentParser):
    """A usage error in one line, naming where the options are (argparse prints the whole
    usage first, 9 lines for `rmfc table`); exit code 2 as argparse's. The subcommands'
    parsers are of this class too (add_subparsers makes them of the parent's)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (`{self.prog} --help` lists the options)\n")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="rmfc", description="Fly, record, score and compare quadrotor control laws "
                "(R-MFC of Bouzid et al. 2017, MFC, backstepping, ...) headless or through the ROS 2 "
                "nodes. `rmfc COMMAND --help` says more.")
    sub = p.add_subparsers(dest="command", required=True)
    _run_parser(sub)
    _check_parser(sub)
    _offline_parsers(sub)
    _study_parsers(sub)
    return p


def main(argv=None) -> int:
    default_environment()
    args = build_parser().parse_args(argv)
    if getattr(args, "executor", None):
        os.environ["RMFC_EXECUTOR"] = args.executor   # this process, its workers and node processes
    # SIGTERM (timeout, a CI runner) ends a command as Ctrl-C does: its run interrupted, its
    # node processes ended, its bag closed; Python's default would kill it where it stands
    signal.signal(signal.SIGTERM, _terminated)
    try:
        return args.func(args)
    except ConfigError as e:
        print(f"rmfc: error: {e}", file=sys.stderr)
        return 2
    except Terminated:
        print("rmfc: terminated (SIGTERM)", file=sys.stderr)
        return 143
    except KeyboardInterrupt:
        print("rmfc: interrupted", file=sys.stderr)
        return 130


def _terminated(signum, frame) -> None:
    raise Terminated
