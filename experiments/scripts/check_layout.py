#!/usr/bin/python3
"""experiments/scripts/check_layout.py: read a run file (and optionally its
Minari export) with h5py and check the layout docs/hdf5-layout.md documents:
every group, dataset and attribute, their types and shapes, and that the
pieces agree (episode offsets, decision paths, the configuration text and its
attributes, the Minari copy of each episode).

    /usr/bin/python3 experiments/scripts/check_layout.py RUN.h5 \\
        [--minari DIR] [--episodes E] [--steps S] [--generations G] \\
        [--levels L] [--champion HOST_ID] [--test-solved K]

The --expected counts come from the writer (the C++ test passes them), so
the check can fail. Prints "layout ok: ..." and exits 0, or lists every
failure and exits 1.
"""

import argparse
import json
import math
import os
import sys
import tomllib

import h5py
import numpy as np

LAYOUT_VERSION = 2
DOCS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "hdf5-layout.md")


def documented_tables(path=DOCS):
    """The column tables of docs/hdf5-layout.md (rendered from the C++ record
    declarations, records.cpp; a test keeps them equal): name -> list of
    (column, kind, width), kind one of b (bool), e (enum), s (string), u, i,
    f (numpy kinds), width None for 1-D or the name of the second dimension."""
    tables, name = {}, None
    for line in open(path, encoding="utf-8"):
        line = line.rstrip("\n")
        if line.startswith("<!-- columns: "):
            name = line[len("<!-- columns: "):-len(" -->")]
            tables[name] = []
        elif name and line.startswith("| `"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            column, stored = cells[0].strip("`"), cells[1]
            width = stored.split("(N x ")[1].rstrip(")") if "(N x " in stored else None
            base = stored.split(" ")[0]
            kind = {"bool": "b", "enum": "e", "string": "s", "uint8": "u", "uint64": "u",
                    "int32": "i", "int64": "i", "float64": "f"}[base]
            tables[name].append((column, kind, width))
        elif name and not line.startswith("|"):
            name = None
    return tables


TABLES = documented_tables()

failures = []


def fail(message):
    failures.append(message)


def check(condition, message):
    if not condition:
        fail(message)
    return condition


def kind(dataset):
    """'b' for h5py's boolean (the int8 enum FALSE/TRUE), else the numpy kind."""
    return dataset.dtype.kind


def is_bool(dataset):
    return dataset.dtype == np.bool_


def need(group, name, what="dataset"):
    if check(name in group, f"missing {what} {group.name}/{name}".replace("//", "/")):
        return group[name]
    return None


def check_table(group, table, widths, optional=()):
    """Every column of the documented `table` in `group`: present, of its
    kind, as wide as `widths` says, all of one length. Returns the length."""
    rows = None
    for column, k, width in TABLES[table]:
        if column in optional and column not in group:
            continue
        d = need(group, column)
        if d is None:
            continue
        if k == "b":
            ok = is_bool(d)
        elif k == "e":
            ok = h5py.check_enum_dtype(d.dtype) is not None
        elif k == "s":
            ok = h5py.check_string_dtype(d.dtype) is not None
        else:
            ok = kind(d) == k
        check(ok, f"{d.name}: dtype {d.dtype}, expected kind {k}")
        expected_rank = 1 if width is None else 2
        if check(d.ndim == expected_rank, f"{d.name}: rank {d.ndim}, expected {expected_rank}"):
            if width is not None and width in widths:
                check(d.shape[1] == widths[width], f"{d.name}: {d.shape[1]} columns, expected "
                      f"{widths[width]} ({width})")
        if rows is None:
            rows = d.shape[0]
        check(d.shape[0] == rows, f"{d.name}: {d.shape[0]} rows, expected {rows}")
    return rows or 0


def check_level(group, point_dim_unused=None):
    s = need(group, "symbionts", "group")
    h = need(group, "hosts", "group")
    if s is None or h is None:
        return
    check_table(s, "symbionts", {})
    check_table(h, "hosts", {})
    check_table(h, "host_outcomes", {})
    need(s, "code")
    need(h, "members")
    if failures:
        return
    n = s["id"].shape[0]
    check(s["code"].shape == (int(s["code_length"][()].sum()), 4),
          f"{s.name}/code: shape {s['code'].shape}, expected (sum of code_length, 4)")
    check(s["action"].shape == (n,), f"{s.name}/action: shape {s['action'].shape}")
    check(list(s["id"][()]) == sorted(s["id"][()]), f"{s.name}/id: not ascending")
    check(h["members"].shape[0] == int(h["member_count"][()].sum()),
          f"{h.name}/members: {h['members'].shape[0]} values, member_count sums to "
          f"{int(h['member_count'][()].sum())}")
    check(h["outcome_G"].shape[0] == int(h["outcome_count"][()].sum()),
          f"{h.name}/outcome_G: length does not match outcome_count")
    ids = set(int(x) for x in s["id"][()])
    check(all(int(m) in ids for m in h["members"][()]), f"{h.name}/members: names unknown symbionts")
    check(group.attrs["hosts"] == h["id"].shape[0], f"{group.name}: attribute hosts")


def check_run_file(path, args):
    f = h5py.File(path, "r")
    summary = {}
    # Root attributes.
    for name in ["layout_version", "program", "program_version", "created_utc", "run_name",
                 "domain", "seed", "complete"]:
        check(name in f.attrs, f"missing root attribute {name}")
    if failures:
        return summary
    check(f.attrs["layout_version"] == LAYOUT_VERSION,
          f"layout_version {f.attrs['layout_version']}, expected {LAYOUT_VERSION}")
    check(f.attrs["program"] == "sbb-testbed", f"program {f.attrs['program']!r}")
    check(isinstance(f.attrs["complete"], np.bool_), "complete: not a boolean as h5py reads it")

    # The configuration: its text, which TOML readers parse.
    text = f["config/toml"].asstr()[()]
    config = tomllib.loads(text)
    check(config["domain"]["name"] == f.attrs["domain"], "/config: [domain] name differs from root")

    # World and task.
    need(f, "world/text")
    check("name" in f["world"].attrs, "/world: no attribute name")
    task = f["task"]
    state_dim = int(task.attrs["state_dim"])
    raw_dim = int(task.attrs["raw_dim"])
    for name, n in [("state_names", state_dim), ("raw_state_names", raw_dim),
                    ("action_names", int(task.attrs["num_actions"])),
                    ("point_names", int(task.attrs["point_dim"]))]:
        d = need(task, name)
        if d is not None:
            check(d.shape == (n,), f"/task/{name}: shape {d.shape}, expected ({n},)")
    for name in ["point_routines", "reward_modes", "end_reasons"]:
        need(task, name)

    # Schedule: one row per [[phase]] of the configuration.
    sched = f["schedule"]
    phases = check_table(sched, "schedule", {})
    check(phases == len(config.get("phase", [])),
          f"/schedule: {phases} rows, the configuration has {len(config.get('phase', []))} phases")
    level = need(sched, "level")
    if level is not None:
        check(h5py.check_enum_dtype(level.dtype) == {"NEW": 0, "CONTINUE": 1, "LOAD": 2},
              f"/schedule/level: enum {h5py.check_enum_dtype(level.dtype)}")
    for name, k in [("evaluation_seed", "u"), ("validation", "i"), ("test", "i"),
                    ("checkpoint_every", "i"), ("log_training_every", "i")]:
        if check(name in sched.attrs, f"/schedule: no attribute {name}"):
            check(np.asarray(sched.attrs[name]).dtype.kind == k,
                  f"/schedule attribute {name}: dtype {np.asarray(sched.attrs[name]).dtype}")

    # Generations.
    gens = f["generations"]
    rows = check_table(gens, "generations", {})
    host_rows = check_table(f["generation_hosts"], "generation_hosts", {})
    if host_rows:
        g = f["generation_hosts/generation"][()]
        check(np.all(np.diff(g) >= 0) and g.max() < rows,
              "/generation_hosts/generation: not ascending rows of /generations")
    if args.generations is not None:
        check(rows == args.generations, f"generations: {rows} rows, expected {args.generations}")
    if rows:
        check(list(gens["generation"][()]) == list(range(rows)),
              "/generations/generation: not 0, 1, 2, ...")
    summary["generations"] = rows

    # Episode index and steps.
    ep = f["episodes"]
    st = f["steps"]
    path_levels = int(ep.attrs["path_levels"])
    raw_only = bool(st.attrs["observation_is_raw_state"])
    widths = {"8": 8, "state_dim": state_dim, "raw_dim": raw_dim, "path_levels": path_levels}
    E = check_table(ep, "episodes", widths)
    S = check_table(st, "steps", widths, optional=("observation",))
    check(raw_only == ("observation" not in st),
          "/steps: observation_is_raw_state does not say whether observation is stored")
    observation = st["raw_state"] if raw_only else st["observation"]
    if failures:
        return summary
    check(h5py.check_enum_dtype(ep["set"].dtype) == {"TRAINING": 0, "VALIDATION": 1, "TEST": 2},
          f"/episodes/set: enum {h5py.check_enum_dtype(ep['set'].dtype)}")
    for name in ["solved", "context_known"]:
        check(is_bool(ep[name]), f"/episodes/{name}: dtype {ep[name].dtype}, expected bool")
    for name in ["terminated", "truncated"]:
        check(is_bool(st[name]), f"/steps/{name}: dtype {st[name].dtype}, expected bool")
    check(ep["point"].shape == (E, 8), f"/episodes/point: shape {ep['point'].shape}")
    check(ep["final_observation"].shape == (E, state_dim), "/episodes/final_observation: shape")
    check(ep["final_raw_state"].shape == (E, raw_dim), "/episodes/final_raw_state: shape")
    check(st["raw_state"].chunks is not None and st["raw_state"].compression == "gzip",
          "/steps/raw_state: not chunked and gzip-compressed")
    check(st["raw_state"].maxshape[0] is None, "/steps/raw_state: not extendible")
    if args.episodes is not None:
        check(E == args.episodes, f"episodes: {E} in the file, expected {args.episodes}")
    if args.steps is not None:
        check(S == args.steps, f"steps: {S} in the file, expected {args.steps}")
    summary["episodes"], summary["steps"] = E, S

    start, length = ep["start"][()], ep["length"][()]
    check(E == 0 or start[0] == 0, "/episodes/start: the first episode does not start at 0")
    check(np.all(start[1:] == start[:-1] + length[:-1]), "/episodes/start: not cumulative")
    check(int(length.sum()) == S, f"/episodes/length sums to {int(length.sum())}, /steps has {S}")
    check(np.all(ep["steps"][()] == length), "/episodes/steps differs from length")
    reward = st["reward"][()]
    term, trunc = st["terminated"][()], st["truncated"][()]
    host_ids = st["path_host_id"][()]
    bids = st["path_bid"][()]
    levels = ep["level"][()]
    for e in range(E):
        a, n = int(start[e]), int(length[e])
        ended = term[a:a + n] | trunc[a:a + n]
        check(ended[-1] and not ended[:-1].any(),
              f"episode {e}: terminated/truncated not exactly at its last step")
        total = 0.0
        for r in reward[a:a + n]:
            total += float(r)
        check(math.isclose(total, ep["raw_return"][e], rel_tol=1e-12, abs_tol=1e-12),
              f"episode {e}: rewards sum to {total}, raw_return is {ep['raw_return'][e]}")
        top = int(levels[e])
        check(np.all(host_ids[a:a + n, top] == ep["host_id"][e]),
              f"episode {e}: path_host_id at its top level is not its host")
        check(np.all(host_ids[a:a + n, top + 1:] == -1) and np.all(np.isnan(bids[a:a + n, top + 1:])),
              f"episode {e}: decision path not padded above level {top}")
        check(np.all(host_ids[a:a + n, :top + 1] >= 0), f"episode {e}: decision path has holes")
        if failures:
            break

    # The final section and the checkpoint.
    if f.attrs["complete"]:
        fin = f["final"]
        n_levels = int(fin.attrs["levels"])
        if args.levels is not None:
            check(n_levels == args.levels, f"/final: {n_levels} levels, expected {args.levels}")
        for l in range(n_levels):
            g = need(fin["levels"], f"level_{l}", "group")
            if g is not None:
                check(isinstance(g.attrs["frozen"], np.bool_), f"{g.name}: frozen not a boolean")
                check_level(g)
        n_test_points = fin["test_points"]["id"].shape[0]
        for l in range(n_levels):
            g = fin["levels"][f"level_{l}"]
            if "test" in g:
                rows = check_table(g["test"], "host_tests", {})
                check(rows == g.attrs["hosts"] * n_test_points,
                      f"{g.name}/test: {rows} rows, expected hosts x test points")
            if "training" in g:
                t = g["training"]
                rows = check_table(t, "host_tests", {})
                n_points = check_table(t["points"], "points", {})
                check(rows == g.attrs["hosts"] * n_points,
                      f"{t.name}: {rows} rows, expected hosts x its {n_points} points")
            if "validation" in g:
                v = g["validation"]
                check(v["solved"].shape == (g.attrs["hosts"],) and v["mean_G"].shape == (g.attrs["hosts"],),
                      f"{v.name}: not one value per host")
                check(0 <= v.attrs["champion"] < g.attrs["hosts"], f"{v.name}: champion out of range")
        check("training_points" not in f, "/training_points: left behind by the final section")
        champ = fin["champion"]
        if "tree" in champ:
            rows = check_table(champ["tree"], "policy_tree", {})
            t = champ["tree"]
            check(rows > 0 and t["host_id"][0] == champ.attrs["host_id"] and t["parent"][0] == -1,
                  "/final/champion/tree: does not start at the champion")
            check(np.all(t["parent"][()] < np.arange(rows)), "/final/champion/tree: a parent after its child")
        if args.champion is not None:
            check(champ.attrs["host_id"] == args.champion,
                  f"/final/champion host_id {champ.attrs['host_id']}, expected {args.champion}")
        for set_name, points in [("validation", "validation_points"), ("test", "test_points")]:
            g = champ[set_name]
            check(is_bool(g["solved"]), f"{g.name}/solved: dtype {g['solved'].dtype}")
            check(g["solved"][()].sum() == g.attrs["solved_count"], f"{g.name}: solved_count")
            check(np.allclose(g["G"][()].mean(), g.attrs["mean_G"]), f"{g.name}: mean_G")
            check(np.array_equal(g["point_id"][()], fin[points]["id"][()]),
                  f"{g.name}/point_id differs from /final/{points}/id")
            check(fin[points]["v"].shape == (g["G"].shape[0], 8), f"/final/{points}/v: shape")
        if args.test_solved is not None:
            check(champ["test"].attrs["solved_count"] == args.test_solved,
                  f"champion test solved {champ['test'].attrs['solved_count']}, expected "
                  f"{args.test_solved}")
        n_test = champ["test"]["G"].shape[0]
        test_rows = np.flatnonzero(ep["set"][()] == 2)
        check(len(test_rows) <= n_test, f"{len(test_rows)} TEST episodes, {n_test} test points")
        check(np.array_equal(ep["G"][()][test_rows], champ["test"]["G"][()][:len(test_rows)]),
              "TEST episodes' G differ from /final/champion/test/G")
        if args.test_episodes is not None:
            check(len(test_rows) == args.test_episodes,
                  f"{len(test_rows)} TEST episodes, expected {args.test_episodes}")
        check(np.all(ep["host_id"][()][test_rows] == champ.attrs["host_id"]),
              "TEST episodes not played by the champion")
        summary["levels"] = n_levels
    if check("checkpoint" in f, "missing /checkpoint") or not f.attrs["complete"]:
        if "checkpoint" in f:
            c = f["checkpoint"]
            for name in ["generation", "phase", "phase_generation", "phase_started",
                         "next_symbiont_id", "next_host_id", "next_point_id", "point_rng_state",
                         "point_rng_increment", "variation_rng_state", "variation_rng_increment",
                         "frozen_levels", "generation_rows", "episode_rows", "step_rows"]:
                check(name in c.attrs, f"/checkpoint: no attribute {name}")
            check(c.attrs["point_rng_state"].dtype == np.uint64, "/checkpoint: rng state not uint64")
            check_level(c["current"])
            for l in range(int(c.attrs["frozen_levels"])):
                check_level(c["frozen"][f"level_{l}"])
            check(c["points/v"].shape[1] == 8, "/checkpoint/points/v: not 8 values a point")
    summary["state_dim"] = state_dim
    summary["num_actions"] = int(task.attrs["num_actions"])
    summary["file"] = f
    return summary


def check_minari(directory, run):
    data = os.path.join(directory, "data")
    meta_path = os.path.join(data, "metadata.json")
    if not check(os.path.isfile(meta_path), f"missing {meta_path}"):
        return
    meta = json.load(open(meta_path))
    for key in ["dataset_id", "total_episodes", "total_steps", "observation_space",
                "action_space", "minari_version", "data_format"]:
        check(key in meta, f"metadata.json: no {key}")
    if failures:
        return
    obs_space = json.loads(meta["observation_space"])
    act_space = json.loads(meta["action_space"])
    check(obs_space["type"] == "Box" and obs_space["shape"] == [run["state_dim"]],
          f"observation_space {obs_space}")
    check(len(obs_space["low"]) == run["state_dim"] and math.isinf(obs_space["low"][0]),
          "observation_space low")
    check(act_space == {"type": "Discrete", "dtype": "int64", "start": 0, "n": run["num_actions"]},
          f"action_space {act_space}")
    check(meta["data_format"] == "hdf5", "data_format")
    f = h5py.File(os.path.join(data, "main_data.hdf5"), "r")
    E = meta["total_episodes"]
    check(sorted(f.keys(), key=lambda k: int(k.split("_")[1])) == [f"episode_{k}" for k in range(E)],
          f"main_data.hdf5 groups are not episode_0..episode_{E - 1}")
    src = run["file"]
    start, length = src["episodes/start"][()], src["episodes/length"][()]
    total = 0
    for k in range(E):
        g = f[f"episode_{k}"]
        n = int(g.attrs["total_steps"])
        total += n
        check(g.attrs["id"] == k, f"episode_{k}: id {g.attrs['id']}")
        check(g["observations"].shape == (n + 1, run["state_dim"]), f"episode_{k}/observations shape")
        check(g["observations"].dtype == np.float64, f"episode_{k}/observations dtype")
        check(g["actions"].shape == (n,) and g["actions"].dtype == np.int64, f"episode_{k}/actions")
        check(g["rewards"].shape == (n,) and g["rewards"].dtype == np.float64, f"episode_{k}/rewards")
        for name in ["terminations", "truncations"]:
            check(g[name].shape == (n,) and g[name].dtype == np.bool_, f"episode_{k}/{name}")
        e = int(g.attrs["sbb_episode"])
        a = int(start[e])
        check(n == length[e], f"episode_{k}: {n} steps, run file episode {e} has {length[e]}")
        steps_obs = src["steps/raw_state"] if src["steps"].attrs["observation_is_raw_state"] \
            else src["steps/observation"]
        obs = np.vstack([steps_obs[a:a + n], src["episodes/final_observation"][e]])
        check(np.array_equal(g["observations"][()], obs), f"episode_{k}: observations differ from the run file")
        check(np.array_equal(g["actions"][()], src["steps/action"][a:a + n]), f"episode_{k}: actions differ")
        check(np.array_equal(g["terminations"][()], src["steps/terminated"][a:a + n]),
              f"episode_{k}: terminations differ")
        if failures:
            break
    check(total == meta["total_steps"], f"metadata total_steps {meta['total_steps']}, groups hold {total}")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run_file")
    p.add_argument("--minari", help="a Minari export of the run file to check too")
    p.add_argument("--episodes", type=int)
    p.add_argument("--steps", type=int)
    p.add_argument("--generations", type=int)
    p.add_argument("--levels", type=int)
    p.add_argument("--champion", type=int)
    p.add_argument("--test-solved", type=int)
    p.add_argument("--test-episodes", type=int)
    args = p.parse_args()
    try:
        run = check_run_file(args.run_file, args)
        if args.minari and not failures:
            check_minari(args.minari, run)
    except (KeyError, OSError, ValueError) as e:
        fail(f"{type(e).__name__}: {e}")
    if failures:
        for m in failures:
            print("FAIL:", m)
        return 1
    print(f"layout ok: {args.run_file}: {run['generations']} generations, {run['episodes']} "
          f"episodes, {run['steps']} steps" + (f"; Minari export {args.minari}" if args.minari else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
