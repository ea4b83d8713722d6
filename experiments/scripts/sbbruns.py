"""experiments/scripts/sbbruns.py: the run-file reader of the analyses.

The one module of experiments/scripts/report.py that knows the HDF5 layout
of run files (docs/hdf5-layout.md) and of batch manifests (`sbb batch`'s
DIR/batch.toml). Everything else works on the plain Python objects below,
so a record added to run files changes this file only. The Python package
ships this file as sbb_testbed.sbbruns: its open_run reads run files
through it too (docs/python.md), one code path for both.

    import sbbruns
    batch = sbbruns.load_batch("runs/")       # a folder of run files (+ manifest)
    for trial in batch.trials:
        print(trial.run_name, trial.seed, trial.champion.test_solved.sum())

Records the layout may not hold (a part switched off, such as `[run]
record_host_tests = false`; a record layout version 2 does not have; a
baseline learner's file, which has no levels) raise `Missing`
with the record's name, so a caller can say what is missing instead of
failing. Every path this module reads is named in one place, the
`Trial` class attributes below (docs/analyses.md, "Records the report
reads").
"""

import dataclasses
import glob
import os
import tomllib

import h5py
import numpy as np

LAYOUT_VERSION = 2  # docs/hdf5-layout.md, Versions: readers refuse other versions
# The baselines' files (runfile/baseline_file.cpp, docs/baselines.md)
# are of the same layout version, with SBB's champion records and episode
# log; they are recognised by the root attribute `learner`.
TRAINING, VALIDATION, TEST = 0, 1, 2  # /episodes set

# The thesis's styles (Chapter 5), recognised in run names
# ("pinball-layered", "truck-modular", ...), and the baselines.
STYLES = ("Monolithic", "Incremental", "Modular", "Layered")
BASELINES = ("SARSA", "TreeGP")


class Missing(Exception):
    """A record the analysis needs is not in the run file."""

    def __init__(self, record, path=""):
        super().__init__(f"record missing: {record}" + (f" ({path})" if path else ""))
        self.record = record
        self.path = path


def _str(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def _strings(ds):
    return [_str(s) for s in ds[()]]


def _split(values, counts):
    """CSR columns (docs/hdf5-layout.md, Conventions) as one array per owner."""
    counts = np.asarray(counts, dtype=np.int64)
    return np.split(np.asarray(values), np.cumsum(counts)[:-1]) if len(counts) else []


def effective_mask(code, registers, state_dim):
    """Intron removal as sbb/program.h's effective_mask: scanning backwards
    from the live set {R0}, an instruction is effective iff its destination
    is live; an effective one-argument op (cos, log, exp) kills its
    destination; an effective instruction with a register source makes that
    register live. `code` is C x 4 (op, from_state, dst, src)."""
    live = {0}
    mask = np.zeros(len(code), dtype=bool)
    for k in range(len(code) - 1, -1, -1):
        op, from_state, dst, src = (int(v) for v in code[k])
        dst %= registers
        if dst not in live:
            continue
        mask[k] = True
        if op % 8 in (4, 5, 6):
            live.discard(dst)
        if not from_state:
            live.add(src % registers)
    return mask


@dataclasses.dataclass
class Level:
    """One level group (/final/levels/level_k): hosts and symbionts."""
    index: int
    frozen: bool
    host_ids: np.ndarray          # by host index
    host_members: list            # per host: symbiont ids (ascending)
    symbiont_ids: np.ndarray
    symbiont_action: np.ndarray   # level 0: atomic action; above: host index of the level below
    symbiont_effective: np.ndarray  # effective instructions per symbiont (intron removal)
    symbiont_length: np.ndarray   # instructions as evolved

    def symbiont_rows(self, ids):
        """Rows of the symbiont table for symbiont ids."""
        where = {int(s): i for i, s in enumerate(self.symbiont_ids)}
        return np.array([where[int(s)] for s in ids], dtype=np.int64)


@dataclasses.dataclass
class Champion:
    level: int       # a baseline's champion is its level 0 (its file says -1: no levels)
    host: int        # index in its level's host table (-1: a baseline)
    host_id: int
    test_point_id: np.ndarray
    test_solved: np.ndarray  # bool per test point
    test_steps: np.ndarray
    test_G: np.ndarray
    validation_solved: np.ndarray


@dataclasses.dataclass
class Episode:
    """One logged episode, its N steps and N+1 raw states."""
    number: int      # /episodes row
    point_id: int
    point: np.ndarray
    level: int
    host_id: int
    solved: bool
    reason: str
    raw: np.ndarray          # (N+1) x raw_dim
    action: np.ndarray       # N atomic actions
    path_host: np.ndarray    # N x L host index per level (column 0: the level-0 host)
    path_symbiont: np.ndarray  # N x L winning symbiont id per level
    # The rest of the step record (sbb_testbed.open_run's episodes, Minari's
    # arrays): what the policy saw, (N+1) x state_dim (the raw state when
    # the log stores no observations), the rewards and end flags, N each,
    # and the winning bids, N x L; the episode's set and G.
    observation: np.ndarray = None
    reward: np.ndarray = None
    terminated: np.ndarray = None
    truncated: np.ndarray = None
    path_bid: np.ndarray = None
    set: int = -1
    G: float = float("nan")


class Trial:
    """One run file. Cheap records are read at once; episodes and the host
    tests on demand."""

    # --- where the records are (docs/hdf5-layout.md, layout version 2) -----
    # Every path read below is named here once (docs/analyses.md, "Records
    # the report reads").
    HOST_TEST = "final/levels/level_{level}/test"  # [run] record_host_tests: host, point, solved, steps, G rows
    POLICY_TREE = "final/champion/tree"            # [run] record_policy_tree: one row per member symbiont
    LEVEL_VALIDATION = "final/levels/level_{level}/validation"  # [run] record_level_champions: solved,
                                                   # mean_G per host; attribute `champion` (host index)
    TRAINING = "final/levels/level_{level}/training"  # [run] record_training_points: points/ (id, v) and
                                                   # host, point, solved, G rows, host-major
    BASELINE_CURVE = "training_curve"              # baselines: the x axis, then one column per series

    def __init__(self, path):
        self.path = path
        with h5py.File(path, "r") as f:
            version = int(f.attrs.get("layout_version", -1))
            learner = _str(f.attrs["learner"]) if "learner" in f.attrs else "sbb"
            if version != LAYOUT_VERSION:
                raise ValueError(f"{path}: run file layout version {version}; "
                                 f"this reader reads version {LAYOUT_VERSION}")
            self._learner = learner
            self.run_name = _str(f.attrs["run_name"])
            self.domain = _str(f.attrs["domain"])
            self.seed = int(f.attrs["seed"])
            self.complete = bool(f.attrs["complete"])
            self.config_text = f["config/toml"].asstr()[()]
            try:
                self.config = tomllib.loads(self.config_text)
            except tomllib.TOMLDecodeError:
                self.config = {}
            self.world_text = f["world/text"].asstr()[()] if "world/text" in f else ""
            self.world_name = os.path.basename(_str(f["world"].attrs.get("name", ""))) if "world" in f else ""
            t = f["task"]
            self.registers = int(t.attrs["registers"])
            self.state_dim = int(t.attrs["state_dim"])
            self.action_names = _strings(t["action_names"])
            self.raw_state_names = _strings(t["raw_state_names"])
            self.point_names = _strings(t["point_names"])
            self.end_reasons = _strings(t["end_reasons"])
            g = f["generations"]
            self.generations = {k: g[k][()] for k in g}
            self.levels = []
            self.champion = None
            self.test_points = None
            self.tree = None  # the policy tree record: {column: array}, None when absent
            if self.complete and "final" in f:
                fl = f["final/levels"]
                n = int(f["final"].attrs["levels"])
                self.levels = [self._level(fl[f"level_{k}"], k) for k in range(n)]
                c = f["final/champion"]
                if self.POLICY_TREE in f:
                    g = f[self.POLICY_TREE]
                    self.tree = {k: g[k][()] for k in g}
                self.champion = Champion(
                    level=max(int(c.attrs["level"]), 0), host=int(c.attrs["host"]),
                    host_id=int(c.attrs["host_id"]),
                    test_point_id=c["test/point_id"][()], test_solved=c["test/solved"][()].astype(bool),
                    test_steps=c["test/steps"][()], test_G=c["test/G"][()],
                    validation_solved=c["validation/solved"][()].astype(bool))
                self.test_points = f["final/test_points/v"][()]

    def _level(self, g, k):
        h, s = g["hosts"], g["symbionts"]
        code = s["code"][()]
        programs = _split(code, s["code_length"][()])
        effective = np.array([int(effective_mask(p, self.registers, self.state_dim).sum())
                              for p in programs], dtype=np.int64)
        return Level(index=k, frozen=bool(g.attrs.get("frozen", True)), host_ids=h["id"][()],
                     host_members=_split(h["members"][()], h["member_count"][()]),
                     symbiont_ids=s["id"][()], symbiont_action=s["action"][()],
                     symbiont_effective=effective, symbiont_length=s["code_length"][()])

    # --- identity ---------------------------------------------------------
    @property
    def learner(self):
        """"sbb", or a baseline's: the root attribute `learner` of its file,
        else `[learner] kind` of the configuration (issue 10)."""
        if self._learner != "sbb":
            return self._learner
        return str(self.config.get("learner", {}).get("kind", "sbb"))

    @property
    def level_count(self):
        """Levels of the final policy: the level tables, or 1 for a
        baseline's champion (a single level, without tables)."""
        if self.levels:
            return len(self.levels)
        return 1 if self.champion is not None and self.learner != "sbb" else 0

    @property
    def style(self):
        """The thesis style (Chapter 5) the run name names, a baseline, or
        the run name itself."""
        if self.learner == "sarsa":
            return "SARSA"
        if self.learner == "treegp":
            adfs = self.config.get("treegp", {}).get("adfs")
            wall = "/no wall" if "nowall" in self.run_name else ""
            return f"{adfs}ADF{wall}" if adfs is not None else self.run_name
        low = self.run_name.lower()
        for s in STYLES:
            if s.lower() in low:
                return s
        return self.run_name

    @property
    def plant(self):
        """The plant the run was evolved on: `[domain] plant` of its
        effective configuration ("" for a domain without plants)."""
        return str(self.config.get("domain", {}).get("plant", ""))

    @property
    def experiment(self):
        """Trials of one experiment share their run name and domain."""
        return f"{self.domain}/{self.run_name}"

    @property
    def phase_generations(self):
        """Generations per [[phase]], as configured."""
        return [int(p.get("generations", 0)) for p in self.config.get("phase", [])]

    # --- the champion's policy tree ----------------------------------------
    def policy_tree(self):
        """The hosts the champion uses, per level, top first:
        {level: [host index, ...]} and the edges
        [(level, host, symbiont id, action, effective instructions)]
        (action: the host index of the level below, or the atomic action at
        level 0). From the policy tree record (/final/champion/tree) when
        the file has it, else rebuilt from the level tables the same way
        (breadth first, a host once, under the first symbiont naming it)."""
        if self.champion is None or not self.levels:
            raise Missing("/final (the run is not complete)", self.path)
        if self.tree is not None:
            t = self.tree
            hosts, edges = {}, []
            for r in range(len(t["level"])):
                lv, h = int(t["level"][r]), int(t["host"][r])
                if h not in hosts.setdefault(lv, []):
                    hosts[lv].append(h)
                edges.append((lv, h, int(t["symbiont_id"][r]), int(t["action"][r]), int(t["effective_length"][r])))
            for lv in range(self.champion.level):  # a level whose hosts have no members
                hosts.setdefault(lv, [])
            return dict(sorted(hosts.items(), reverse=True)), edges
        hosts = {self.champion.level: [self.champion.host]}
        edges = []
        for lv in range(self.champion.level, -1, -1):
            level = self.levels[lv]
            below = []
            for h in hosts[lv]:
                rows = level.symbiont_rows(level.host_members[h])
                for r in rows:
                    a = int(level.symbiont_action[r])
                    edges.append((lv, h, int(level.symbiont_ids[r]), a, int(level.symbiont_effective[r])))
                    if lv > 0 and a not in below:
                        below.append(a)
            if lv > 0:
                hosts[lv - 1] = below
        return hosts, edges

    def tree_host_sizes(self):
        """{level: [(symbionts, mean effective instructions per symbiont)]}
        for each host of the champion's policy tree (Figures 5.9, 5.10)."""
        hosts, edges = self.policy_tree()
        out = {}
        for lv, hs in hosts.items():
            out[lv] = []
            for h in hs:
                eff = [e[4] for e in edges if e[0] == lv and e[1] == h]
                out[lv].append((len(eff), float(np.mean(eff)) if eff else 0.0))
        return out

    # --- episodes ----------------------------------------------------------
    def test_episodes(self, limit=None):
        """The champion's logged TEST episodes, in test-set order."""
        return self._episodes(TEST, limit)

    def episode_count(self):
        """Logged episodes (rows of /episodes)."""
        with h5py.File(self.path, "r") as f:
            return int(f["episodes/set"].shape[0]) if "episodes" in f else 0

    def episode(self, number):
        """Logged episode `number` (a /episodes row, 0-based), any set."""
        n = self.episode_count()
        if not 0 <= number < n:
            raise IndexError(f"{self.path}: episode {number} is out of range: the file holds "
                             + (f"episodes 0..{n - 1}" if n else "no episodes"))
        return self._read_episodes(rows=np.array([number]))[0]

    def _episodes(self, which, limit=None):
        return self._read_episodes(which=which, limit=limit)

    def _read_episodes(self, which=None, limit=None, rows=None):
        out = []
        with h5py.File(self.path, "r") as f:
            if "episodes" not in f or f["episodes/set"].shape[0] == 0:
                return out
            ep, st = f["episodes"], f["steps"]
            sets = ep["set"][()]
            if rows is None:
                rows = np.flatnonzero(sets == which)
            if limit is not None:
                rows = rows[:limit]
            if len(rows) == 0:
                return out
            start, length = ep["start"][()], ep["length"][()]
            lo, hi = int(start[rows].min()), int((start[rows] + length[rows]).max())
            raw = st["raw_state"][lo:hi]
            action = st["action"][lo:hi]
            path_host = st["path_host"][lo:hi]
            path_sym = st["path_symbiont"][lo:hi]
            path_bid = st["path_bid"][lo:hi]
            reward, terminated, truncated = (st[k][lo:hi] for k in ("reward", "terminated", "truncated"))
            raw_obs = bool(st.attrs.get("observation_is_raw_state", False))
            seen = raw if raw_obs else st["observation"][lo:hi]
            final_raw = ep["final_raw_state"][()]
            final_seen = final_raw if raw_obs else ep["final_observation"][()]
            cols = {k: ep[k][()] for k in ("point_id", "point", "level", "host_id", "solved", "reason", "G")}
            for e in rows:
                a, n = int(start[e]) - lo, int(length[e])
                out.append(Episode(
                    number=int(e), point_id=int(cols["point_id"][e]), point=cols["point"][e],
                    level=int(cols["level"][e]), host_id=int(cols["host_id"][e]),
                    solved=bool(cols["solved"][e]),
                    reason=self.end_reasons[int(cols["reason"][e])] if 0 <= int(cols["reason"][e]) < len(self.end_reasons) else "?",
                    raw=np.vstack([raw[a:a + n], final_raw[e][None, :]]),
                    action=action[a:a + n], path_host=path_host[a:a + n], path_symbiont=path_sym[a:a + n],
                    observation=np.vstack([seen[a:a + n], final_seen[e][None, :]]),
                    reward=reward[a:a + n], terminated=terminated[a:a + n].astype(bool),
                    truncated=truncated[a:a + n].astype(bool), path_bid=path_bid[a:a + n],
                    set=int(sets[e]), G=float(cols["G"][e])))
        return out

    # --- analysis records (docs/hdf5-layout.md, Final), guarded -------------
    def host_test_outcomes(self, level):
        """Every host of a level (/final/levels/level_L) on every test point,
        each alone: {"solved": H x T bool, "steps": H x T int, "G": H x T}
        by host index and test-set order, from the host tests record (rows
        name their host and point; unrecorded pairs stay unsolved)."""
        name = self.HOST_TEST.format(level=level)
        with h5py.File(self.path, "r") as f:
            if name not in f:
                raise Missing(f"/{name} (every host on every test point; [run] record_host_tests)", self.path)
            g = f[name]
            host, point = g["host"][()].astype(np.int64), g["point"][()].astype(np.int64)
            hosts = len(self.levels[level].host_ids) if level < len(self.levels) else int(host.max(initial=-1)) + 1
            points = len(self.champion.test_solved) if self.champion is not None else int(point.max(initial=-1)) + 1
            out = {"solved": np.zeros((hosts, points), dtype=bool), "steps": np.zeros((hosts, points), dtype=np.int64),
                   "G": np.zeros((hosts, points))}
            out["solved"][host, point] = g["solved"][()].astype(bool)
            out["steps"][host, point] = g["steps"][()]
            out["G"][host, point] = g["G"][()]
            return out

    def champion_per_level(self, level):
        """The champion of a level (chosen on the validation set among that
        level's hosts alone, by the rule that picks the run's champion): its
        host index, from the level validation record."""
        name = self.LEVEL_VALIDATION.format(level=level)
        with h5py.File(self.path, "r") as f:
            if name not in f:
                raise Missing(f"/{name} (the level's own champion, chosen on the validation set; "
                              "[run] record_level_champions)", self.path)
            return int(f[name].attrs["champion"])

    def training_points_solved(self, host, level=0):
        """The training points host `host` (index) of `level` solved in the
        level's last generation: P x point_dim values (start, then goal for
        pinball), in the order of the level's last point population, from
        the training record. A level loaded from another run (a first
        `level = "load"` phase, such as pinball-alternate-goal's level 0)
        was trained there: its record is read from that run's file (the
        effective configuration's `from`) when that file is at hand and holds
        the same hosts."""
        name = self.TRAINING.format(level=level)
        for path in self._training_sources(level):
            with h5py.File(path, "r") as f:
                if name not in f:
                    continue
                if path != self.path and not np.array_equal(
                        f[f"final/levels/level_{level}/hosts/id"][()], self.levels[level].host_ids):
                    continue
                g = f[name]
                rows = (g["host"][()] == host) & g["solved"][()].astype(bool)
                return g["points/v"][()][g["point"][()][rows]][:, :len(self.point_names)]
        src = self._loaded_from()
        raise Missing(f"/{name} (the level's last training points; [run] record_training_points"
                      + (f"; a loaded level's are in the run it was loaded from, {src}" if src else "") + ")", self.path)

    def _loaded_from(self):
        phases = self.config.get("phase", [])
        return phases[0].get("from") if phases and phases[0].get("level") == "load" else None

    def _training_sources(self, level):
        src = self._loaded_from()
        return [self.path] + ([src] if src and os.path.exists(src) else [])

    def baseline_curve(self):
        """A baseline's training curve (issue 10, docs/baselines.md): (x,
        {series: y}); the x axis is `episode` (Sarsa) or `generation` (tree
        GP), else the first column (the file keeps creation order)."""
        with h5py.File(self.path, "r") as f:
            if self.BASELINE_CURVE not in f:
                raise Missing(f"/{self.BASELINE_CURVE} (the baseline's training curve)", self.path)
            g = f[self.BASELINE_CURVE]
            keys = list(g)
            if not keys:
                raise Missing(f"/{self.BASELINE_CURVE} columns (the curve is empty)", self.path)
            x = next((k for k in ("episode", "generation") if k in keys), keys[0])
            return g[x][()], {k: g[k][()] for k in keys if k != x}


@dataclasses.dataclass
class Batch:
    path: str
    trials: list
    manifest: dict | None      # batch.toml as read, or None
    problems: list             # what could not be read, and why


def read_manifest(folder):
    """DIR/batch.toml as a dict, None when absent."""
    path = os.path.join(folder, "batch.toml")
    if not os.path.exists(path):
        return None
    with open(path, "rb") as fh:
        return tomllib.load(fh)


def load_batch(folder):
    """Every run file of a folder (a folder of run files is a batch too) and
    its manifest if any. Unreadable files are listed in `problems`."""
    problems = []
    manifest = None
    try:
        manifest = read_manifest(folder)
    except (OSError, tomllib.TOMLDecodeError) as e:
        problems.append(f"{folder}/batch.toml: cannot be read: {e}")
    trials = []
    for path in sorted(glob.glob(os.path.join(folder, "*.h5"))):
        try:
            trials.append(Trial(path))
        except (OSError, KeyError, ValueError) as e:
            problems.append(f"{path}: cannot be read: {e}")
    if manifest:
        have = {os.path.basename(t.path) for t in trials}
        for t in manifest.get("trial", []):
            rf = t.get("run_file", f"{t.get('config')}-seed{t.get('seed')}.h5")
            state = t.get("state", "?")
            if state != "done":
                reason = f": {t['reason']}" if t.get("reason") else ""
                problems.append(f"{folder}: trial {t.get('config')} seed {t.get('seed')} is {state}{reason}")
            elif rf not in have:
                problems.append(f"{folder}: trial {t.get('config')} seed {t.get('seed')} is done "
                                f"in the manifest but {rf} is missing")
            else:  # the manifest's test count against the run file's
                trial = next(x for x in trials if os.path.basename(x.path) == rf)
                if "test_solved" in t and trial.champion is not None \
                        and int(t["test_solved"]) != int(trial.champion.test_solved.sum()):
                    problems.append(f"{folder}: {rf}: the manifest says {t['test_solved']} test points solved, "
                                    f"the run file {int(trial.champion.test_solved.sum())} (the run file is used)")
    return Batch(path=folder, trials=trials, manifest=manifest, problems=problems)


def world_polygons(text):
    """A pinball maze's polygons (list of k x 2 arrays), target (x, y, r) and
    ball radius, from /world/text (docs/pinball.md's maze format)."""
    polys, target, ball = [], None, None
    for line in text.splitlines():
        parts = line.split("#")[0].split()
        if not parts:
            continue
        if parts[0] == "polygon":
            v = np.array([float(x) for x in parts[1:]]).reshape(-1, 2)
            polys.append(v)
        elif parts[0] == "target":
            target = tuple(float(x) for x in parts[1:4])
        elif parts[0] == "ball":
            ball = float(parts[1])
    return polys, target, ball


def truck_world(text):
    """A truck world's walls (list of (x0, x1, y0, y1)) and semi length, from
    /world/text (docs/truck.md's world format)."""
    try:
        w = tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        return [], 14.0
    walls = [(*wl["x"], *wl["y"]) for wl in w.get("wall", [])]
    return walls, float(w.get("truck", {}).get("semi_length", 14.0))
