#!/usr/bin/python3
"""Writes the tables of current results in docs/*.md from the committed JSON files.

A generated table sits between two markers in a doc:

    <!-- generated:NAME begin -->
    ...
    <!-- generated:NAME end -->

and this script replaces what lies between them with the table NAME built from the JSON below, so
a doc's numbers are always those of the committed result files. Usage:

    scripts/doc_tables.py            # rewrite every generated region in docs/*.md
    scripts/doc_tables.py --check    # exit 1, naming doc and table, if a region is out of date
    scripts/doc_tables.py --input forest/bench_forest_result_idle.json=/tmp/copy.json
                                     # read that committed file from another path (testing)

A missing file or key is one line naming the file and the key, exit 1 (the other tables are still
written). Debian's python3, standard
library only.
"""

import argparse
import json
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
MARKER = re.compile(r"<!-- generated:([a-z0-9_]+) (begin|end) -->")


class TableError(Exception):
    """A one-line problem with an input file (missing, unreadable, a key absent)."""


class Source:
    """One committed JSON file; every read names the file and the key path when it fails."""

    def __init__(self, rel, overrides):
        self.rel = rel
        path = pathlib.Path(overrides.get(rel, ROOT / rel))
        try:
            self.data = json.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise TableError(f"{rel}: no such file") from None
        except (OSError, ValueError) as e:
            raise TableError(f"{rel}: cannot read JSON: {e}") from None

    def get(self, *keys):
        value = self.data
        for i, key in enumerate(keys):
            if isinstance(value, dict) and key in value:
                value = value[key]
            elif isinstance(value, list) and isinstance(key, int) and 0 <= key < len(value):
                value = value[key]
            else:
                path = ".".join(str(k) for k in keys[: i + 1])
                raise TableError(f"{self.rel}: missing key '{path}'")
        return value

    def has(self, *keys):
        try:
            self.get(*keys)
            return True
        except TableError:
            return False

    def machine_line(self, command, note=""):
        """The command and the machine block (commit, cpu, threads) a table came from."""
        commit = str(self.get("machine", "commit"))[:7]
        cpu = self.get("machine", "cpu")
        threads = self.get("machine", "threads")
        hardware = self.get("machine", "hardware_threads")
        build = self.get("machine", "build_type")
        return (f"From `{self.rel}`: `{command}`{note}, {build} build of commit `{commit}`, "
                f"{cpu}, {threads} threads ({hardware} hardware threads).")


def fixed(x, digits):
    return f"{x:.{digits}f}"


SUPERSCRIPTS = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def sig3(x):
    """Three significant digits, no exponent for the sizes these tables hold."""
    if x == 0:
        return "0"
    if abs(x) >= 1e6:
        mantissa, exponent = f"{x:.2e}".split("e")
        return f"{mantissa}·10" + str(int(exponent)).translate(SUPERSCRIPTS)
    if abs(x) >= 100:
        return f"{x:.0f}"
    if abs(x) >= 10:
        return f"{x:.1f}"
    return f"{x:.2f}"


# ---- results/<suite>/results.json ---------------------------------------------------------------

SUITES = ("smoke", "quick")
METHOD_METRICS = (  # (task, metric, what it is)
    ("human_joints", "mAP@0.10", "mean average precision of joint proposals at 0.10 m"),
    ("human_joints", "joint_acc@0.10", "joints within 0.10 m"),
    ("human_joints", "msJE", "msJE (m, lower is better)"),
    ("human_joints", "worst_joint_acc@0.10", "frames whose worst joint is within 0.10 m"),
    ("human_parts", "part_acc", "per-pixel part accuracy"),
    ("human_parts", "part_mean_class_acc", "mean per-part accuracy"),
    ("human_correspondences", "corr_acc@0.15", "correspondences within 0.15 m geodesic"),
    ("human_correspondences", "corr_mean_error_m", "mean geodesic correspondence error (m)"),
)


def suite_source(suite, overrides):
    return Source(f"results/{suite}/results.json", overrides)


def label(e):
    """What the leaderboard calls an entry: its method, and for a chained run the runs it reads."""
    inputs = e.get("inputs") or {}
    if not inputs:
        return e.get("method") + (f" [{e['run']}]" if e.get("run") else "")
    return e.get("method") + " ← " + ", ".join(i.get("run", n) for n, i in inputs.items())


def entry(source, task, method):
    entries = source.get("entries")
    for i, e in enumerate(entries):
        if e.get("task") == task and label(e) == method:
            return i
    return None


def metric_cell(source, index, metric):
    if index is None or not source.has("entries", index, "metrics", metric):
        return "—"
    value = source.get("entries", index, "metrics", metric, "value")
    low = source.get("entries", index, "metrics", metric, "ci_low")
    high = source.get("entries", index, "metrics", metric, "ci_high")
    return f"{fixed(value, 3)} [{fixed(low, 3)}, {fixed(high, 3)}]"


METHODS_PAGE = ("shotton_parts", "mean_pose", "identity")


def table_results_methods(overrides):
    """Key metrics of every method in the smoke and quick suites (docs/methods.md)."""
    sources = {s: suite_source(s, overrides) for s in SUITES}
    columns = []
    for suite in SUITES:
        methods = []
        for e in sources[suite].get("entries"):
            # The MSIG paper's methods have their own table (docs/methods_msig.md).
            if e.get("method") in METHODS_PAGE and label(e) not in methods:
                methods.append(label(e))
        columns += [(suite, m) for m in methods]
    lines = ["| metric | " + " | ".join(f"{s}: `{m}`" for s, m in columns) + " |",
             "|---|" + "---|" * len(columns)]
    for task, metric, what in METHOD_METRICS:
        cells = [metric_cell(sources[s], entry(sources[s], task, m), metric) for s, m in columns]
        lines.append(f"| `{metric}`: {what} | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append("Value [95% bootstrap interval over test frames]; — where the method does not "
                 "predict that task.")
    for suite in SUITES:
        lines.append(sources[suite].machine_line(f"posebench bench --suite {suite}"))
    return "\n".join(lines)


def table_results_suites(overrides):
    """Per suite, method and task: training and prediction time (docs/benchmarks.md)."""
    lines = ["| suite | task | method | test dataset | train s | predict s | predict frames/s |",
             "|---|---|---|---|---|---|---|"]
    sources = {s: suite_source(s, overrides) for s in SUITES}
    for suite in SUITES:
        source = sources[suite]
        for i, _ in enumerate(source.get("entries")):
            task = source.get("entries", i, "task")
            method = label(source.get("entries", i))
            dataset = source.get("entries", i, "dataset")
            timings = source.get("entries", i, "timings")
            train = fixed(timings["train_s"], 1) if "train_s" in timings else "(shared model)"
            predict = fixed(source.get("entries", i, "timings", "predict_s"), 2)
            rate = sig3(source.get("entries", i, "timings", "predict_frames_per_s"))
            lines.append(f"| {suite} | {task} | `{method}` | {dataset} | {train} | {predict} | "
                         f"{rate} |")
    lines.append("")
    for suite in SUITES:
        lines.append(sources[suite].machine_line(f"posebench bench --suite {suite}"))
    return "\n".join(lines)


def leakage_cell(source, index):
    """Nearest-training-pose percentiles of an entry (m), and whether the run was flagged."""
    if not source.has("entries", index, "leakage", "nearest_train_pose_m"):
        return "—"
    p = [fixed(source.get("entries", index, "leakage", "nearest_train_pose_m", k), 3)
         for k in ("p5", "p50", "p95")]
    flagged = source.get("entries", index, "leakage", "flagged")
    return " / ".join(p) + (" **flagged**" if flagged else "")


def table_results_protocol(overrides):
    """Per suite run: the declared split and its leakage report (docs/benchmarks.md)."""
    suites = SUITES + ("pose_sources",)
    lines = ["| suite | task | method | train → test | disjoint | nearest training pose p5 / p50 / "
             "p95 (m) |", "|---|---|---|---|---|---|"]
    sources = {s: suite_source(s, overrides) for s in suites}
    for suite in suites:
        source = sources[suite]
        for i, _ in enumerate(source.get("entries")):
            task = source.get("entries", i, "task")
            method = label(source.get("entries", i))
            train = source.get("entries", i, "split", "train")
            test = source.get("entries", i, "split", "test")
            disjoint = "yes" if source.get("entries", i, "split", "disjoint") else "**no**"
            lines.append(f"| {suite} | {task} | `{method}` | {train} → {test} | {disjoint} | "
                         f"{leakage_cell(source, i)} |")
    lines.append("")
    for suite in suites:
        lines.append(sources[suite].machine_line(f"posebench bench --suite {suite}"))
    return "\n".join(lines)


def table_results_pose_sources(overrides):
    """The pose_sources suite: mocap-only against mocap + procedural training poses."""
    source = suite_source("pose_sources", overrides)
    metrics = (("mAP@0.10", "mAP@0.10"), ("joint_acc@0.10", "joints within 0.10 m"),
               ("worst_joint_acc@0.10", "worst joint within 0.10 m"), ("msJE", "msJE (m)"))
    lines = ["| method | training poses | " + " | ".join(m[1] for m in metrics) + " |",
             "|---|---|" + "---|" * len(metrics)]
    for i, _ in enumerate(source.get("entries")):
        method = source.get("entries", i, "method")
        train = source.get("entries", i, "split", "train")
        poses = ("2 mocap clips + 50 % procedural" if "procedural" in train
                 else "2 mocap clips")
        cells = [metric_cell(source, i, m[0]) for m in metrics]
        lines.append(f"| `{method}` | {poses} | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append("Test: the third clip (`bvh_boxing_toes`) on body shapes 12–14, which training "
                 "never saw; value [95% bootstrap interval over test frames].")
    lines.append(source.machine_line("posebench bench --suite pose_sources"))
    return "\n".join(lines)


# ---- forest/bench_forest_result_idle.json -------------------------------------------------------


def table_forest_bench(overrides):
    s = Source("forest/bench_forest_result_idle.json", overrides)
    skipped = s.get("skipped")
    threads = s.get("posebench_threads")
    rows = []

    def part(name, make):
        """Rows of one benchmark part, or one 'skipped' row when the run left it out (--skip)."""
        if name in skipped:
            rows.append((f"`{name}`", "skipped in this run (`--skip`)"))
        else:
            rows.extend(make())

    def dense():
        opencv_threads = s.get("opencv_threads")
        out = [("dense: OpenCV RTrees train time, accuracy",
                f"{fixed(s.get('opencv_train_s'), 2)} s on {opencv_threads} thread, "
                f"{fixed(s.get('opencv_accuracy'), 4)}")]
        one_thread = "dense-1-thread" not in skipped
        times = f"{fixed(s.get('posebench_train_s'), 2)} s on {threads} threads"
        if one_thread:
            times = f"{fixed(s.get('posebench_train_s_1_thread'), 2)} s on 1 thread, " + times
        out.append(("dense: posebench train time, accuracy",
                    f"{times}; {fixed(s.get('posebench_accuracy'), 4)}"))
        if s.get("sklearn_available"):
            out.append(("dense: scikit-learn train time (`fit`), accuracy",
                        f"{fixed(s.get('sklearn_train_s'), 2)} s, scikit-learn "
                        f"{s.get('sklearn_version')}, criterion {s.get('sklearn_criterion')}, "
                        f"n_jobs = {s.get('sklearn_n_jobs')}; {fixed(s.get('sklearn_accuracy'), 4)}"))
        if one_thread:
            out.append((f"`speedup_vs_opencv`: posebench on OpenCV's thread count "
                        f"({opencv_threads}), like for like",
                        f"**{fixed(s.get('speedup_vs_opencv'), 1)}×**"))
        out.append((f"`speedup_vs_opencv_all_threads`: posebench on {threads} threads vs OpenCV "
                    f"on {opencv_threads}",
                    f"**{fixed(s.get('speedup_vs_opencv_all_threads'), 1)}×**"))
        if s.get("sklearn_available"):
            out.append(("`speedup_vs_sklearn`: scikit-learn with n_jobs = posebench's threads",
                        f"**{fixed(s.get('speedup_vs_sklearn'), 1)}×**"))
        else:
            out.append(("`speedup_vs_sklearn`",
                        f"not measured: {s.get('sklearn_unavailable_reason')}"))
        return out

    part("dense", dense)
    part("shannon", lambda: [("`depth_feature_evals_per_s_per_core` (Shannon depth training)",
                              sig3(s.get("depth_feature_evals_per_s_per_core")))])
    part("msig", lambda: [(
        "`msig_over_shannon`: MSIG / Shannon training time, same data and trees",
        f"**{fixed(s.get('msig_over_shannon'), 2)}×** "
        f"({fixed(s.get('msig_train_s'), 2)} s / {fixed(s.get('shannon_train_s'), 2)} s)")])
    part("inference", lambda: [(
        "inference, 3 trees, whole 320×240 frames (`DepthForestEvaluator`)",
        f"**{sig3(s.get('inference', 'all_pixels_frames_per_s'))} frames/s** "
        f"({sig3(s.get('inference_pixels_per_s'))} pixels/s); foreground only "
        f"{sig3(s.get('inference', 'foreground_only_frames_per_s'))} frames/s")])
    rows.append(("`one_and_all_threads_identical`",
                 str(s.get("one_and_all_threads_identical")).lower()))
    shas = s.get("model_sha256")
    rows.append(("`model_sha256` (first 8 hex digits)",
                 ", ".join(f"{k} `{v[:8]}`" for k, v in sorted(shas.items()))))
    lines = ["| measure | value |", "|---|---|"] + [f"| {a} | {b} |" for a, b in rows]
    command = "posebench bench forest --json forest/bench_forest_result_idle.json"
    if skipped:
        command += " --skip " + " ".join(skipped)
    lines += ["", s.machine_line(s.data.get("command", command))]
    return "\n".join(lines)


# ---- render/bench_render_result*.json -----------------------------------------------------------


def render_table(rel, command, note, overrides):
    s = Source(rel, overrides)
    cases = s.get("cases")
    backends = []
    keys = []
    cells = {}
    for i, _ in enumerate(cases):
        backend = s.get("cases", i, "backend")
        key = (s.get("cases", i, "width"), s.get("cases", i, "height"),
               s.get("cases", i, "threads"), s.get("cases", i, "parallelism"))
        if backend not in backends:
            backends.append(backend)
        if key not in keys:
            keys.append(key)
        images = s.get("cases", i, "images_per_s")
        ratio = s.get("cases", i, "ratio_to_raw")
        if backend == "embree":
            raw = s.get("cases", i, "raw_raycast_images_per_s")
            cells[(key, backend)] = f"{images:.0f} / {raw:.0f} = **{ratio:.2f}**"
        else:
            cells[(key, backend)] = f"{images:.0f} ({ratio:.2f})"
    keys.sort(key=lambda k: (k[2], k[0] * k[1], k[3]))
    lines = ["| size | threads | parallelism | " + " | ".join(backends) + " |",
             "|---|---|---|" + "---|" * len(backends)]
    for key in keys:
        w, h, t, p = key
        row = [cells.get((key, b), "—") for b in backends]
        lines.append(f"| {w}×{h} | {t} | {p} | " + " | ".join(row) + " |")
    lines += ["", "Images/s end to end (refit or upload, render, resolve); embree: images/s / raw "
              "`rtcIntersect16` images/s of the same run = ratio; other backends: images/s "
              "(ratio to raw).", s.machine_line(s.data.get("command", command), note)]
    return "\n".join(lines)


def table_render_bench(overrides):
    return render_table("render/bench_render_result.json",
                        "posebench bench render --json render/bench_render_result.json", "",
                        overrides)


# ---- scenes/bench_generate_result.json ----------------------------------------------------------


def table_generate_bench(overrides):
    s = Source("scenes/bench_generate_result.json", overrides)
    lines = ["| kind | config | frames/s | images/s | bytes/frame | target images/s |",
             "|---|---|---|---|---|---|"]
    for kind in sorted(s.get("kinds")):
        frames = s.get("kinds", kind, "frames_per_s")
        images = s.get("kinds", kind, "images_per_s")
        size = s.get("kinds", kind, "bytes_per_frame")
        config = s.get("kinds", kind, "config")
        target = "—"
        if s.has("kinds", kind, "target_images_per_s"):
            met = "met" if s.get("kinds", kind, "meets_target") else "**not met**"
            target = f"{s.get('kinds', kind, 'target_images_per_s'):.0f}: {met}"
        lines.append(f"| `{kind}` | `{config}` | {frames:.1f} | {images:.1f} | "
                     f"{size / 1e3:.0f} kB | {target} |")
    threads = s.get("machine", "threads")
    frames = s.get("frames_per_kind")
    command = (f"posebench --threads {threads} bench generate --frames {frames} "
               f"--json scenes/bench_generate_result.json")
    lines += ["", s.machine_line(s.data.get("command", command))]
    return "\n".join(lines)


# ---- results/msig/results.json ----------------------------------------------------------------


def table_results_msig(overrides):
    """PARTS vs MSIG per depth, and the fits without and with ICP (docs/methods_msig.md)."""
    s = suite_source("msig", overrides)
    entries = s.get("entries")
    corr = {}
    fits = []
    for i, e in enumerate(entries):
        depth = s.get("entries", i, "params", "max_depth")
        if e.get("task") == "human_correspondences":
            corr[(depth, e.get("method"))] = i
        elif e.get("method", "").endswith("_fit"):
            fits.append(i)

    def train_s(i):
        t = s.get("entries", i, "timings")
        return t["train_s"] if "train_s" in t else None

    lines = ["| depth | PARTS corr_acc@0.15 | MSIG corr_acc@0.15 | PARTS mean geodesic error (m) | "
             "MSIG mean geodesic error (m) | PARTS train s | MSIG train s | MSIG / PARTS |",
             "|---|---|---|---|---|---|---|---|"]
    for depth in sorted({d for d, _ in corr}):
        p, m = corr.get((depth, "vitruvian_parts")), corr.get((depth, "msig_corr"))
        tp, tm = (train_s(p) if p is not None else None), (train_s(m) if m is not None else None)
        ratio = f"{tm / tp:.2f}×" if tp and tm else "—"
        lines.append(f"| {depth} | {metric_cell(s, p, 'corr_acc@0.15')} | "
                     f"{metric_cell(s, m, 'corr_acc@0.15')} | "
                     f"{metric_cell(s, p, 'corr_mean_error_m')} | "
                     f"{metric_cell(s, m, 'corr_mean_error_m')} | "
                     f"{fixed(tp, 1) if tp else '—'} | {fixed(tm, 1) if tm else '—'} | {ratio} |")
    # The 19 joints of the MSIG paper's evaluation (worst_joint_acc19) when the results have them.
    fit_metrics = ["worst_joint_acc@0.10", "worst_joint_acc@0.20"]
    if any("worst_joint_acc19@0.10" in entries[i].get("metrics", {}) for i in fits):
        fit_metrics += ["worst_joint_acc19@0.10", "worst_joint_acc19@0.20"]
    fit_metrics += ["joint_acc@0.10", "msJE"]
    lines += ["", "| fit | forest depth | ICP alternations | " +
              " | ".join(m if m != "msJE" else "msJE (m)" for m in fit_metrics) + " |",
              "|---|---|---|" + "---|" * len(fit_metrics)]
    for i in fits:
        method = s.get("entries", i, "method")
        depth = s.get("entries", i, "params", "max_depth")
        icp = s.get("entries", i, "params", "icp_iterations")
        cells = [metric_cell(s, i, m) for m in fit_metrics]
        lines.append(f"| `{method}` | {depth} | {icp} | " + " | ".join(cells) + " |")
    lines += ["", "Value [95% bootstrap interval over test frames]; train s: wall-clock training "
              "of that run's model (structure and repopulation).",
              s.machine_line("posebench bench --suite msig")]
    return "\n".join(lines)


def table_results_pose_correction(overrides):
    """The correction methods per estimate source, and the λ and K sweeps (methods_correction)."""
    s = suite_source("pose_correction", overrides)
    entries = s.get("entries")
    methods = ("identity", "ksys_nn", "rfr_correction", "gdpm_correction", "vmf_correction")
    metrics = ("msJE", "joint_acc@0.10", "worst_joint_acc@0.10", "regularity",
               "angle_violation_fraction")

    def source_of(e):
        inputs = e.get("inputs") or {}
        return inputs["estimates"]["run"] if "estimates" in inputs else None

    def params(i):
        return s.get("entries", i, "params") or {}

    main, lam, k = {}, [], []
    for i, e in enumerate(entries):
        if e.get("task") != "skeleton_correction" or source_of(e) is None:
            continue
        p = params(i)
        if e.get("method") == "vmf_correction" and source_of(e) == "shotton":
            if p.get("clusters") == 16:
                lam.append((p.get("lambda"), i))
            if p.get("lambda") == 1:
                k.append((p.get("clusters"), i))
        default = e.get("method") != "vmf_correction" or (
            p.get("clusters") == 16 and p.get("lambda") == 1)
        if default:
            main[(source_of(e), e.get("method"))] = i
    lines = ["| estimates | method | " + " | ".join(metrics) + " |",
             "|---|---|" + "---|" * len(metrics)]
    for source in ("shotton", "msig", "simulator"):
        for method in methods:
            i = main.get((source, method))
            if i is None:
                continue
            cells = [metric_cell(s, i, m) for m in metrics]
            lines.append(f"| {source} | `{method}` | " + " | ".join(cells) + " |")
    for name, sweep in (("λ (K = 16)", lam), ("K (λ = 1)", k)):
        lines += ["", f"| `vmf_correction` on shotton, {name} | msJE | regularity |", "|---|---|---|"]
        for value, i in sorted(sweep, key=lambda t: t[0]):
            lines.append(f"| {value:g} | {metric_cell(s, i, 'msJE')} | "
                         f"{metric_cell(s, i, 'regularity')} |")
    lines += ["", "Value [95% bootstrap interval over test skeletons]; msJE in metres (sum of the "
              "20 joint errors, mean over skeletons; lower is better).",
              s.machine_line("posebench bench --suite pose_correction")]
    return "\n".join(lines)


def table_results_stereo(overrides):
    """Grid feature vs depth comparisons per test set and K, baselines, grid sweep (stereo)."""
    s = suite_source("stereo", overrides)
    entries = s.get("entries")

    def params(i):
        return s.get("entries", i, "params") or {}

    def grid(i):
        p = params(i)
        return (p.get("grid_rows"), p.get("grid_cols"))

    # (test set, method, K) -> {task: index}, at the suite's default grid (the most common one).
    grids = [grid(i) for i, e in enumerate(entries) if e.get("method") == "stereo_grid"]
    main_grid = max(set(grids), key=grids.count) if grids else None
    rows, baselines, sweep = {}, {}, []
    for i, e in enumerate(entries):
        method, task, test = e.get("method"), e.get("task"), e.get("dataset")
        if method in ("stereo_grid", "stereo_depthcmp"):
            if method == "stereo_grid" and grid(i) != main_grid:
                if task == "human_orientation":
                    sweep.append((grid(i), test, params(i).get("num_clusters"), i))
                continue
            rows.setdefault((test, method, params(i).get("num_clusters")), {})[task] = i
        elif task == "human_joints":
            baselines[(test, method)] = i
    tests = sorted({t for t, _, _ in rows}, key=lambda t: (t.endswith("far"), t))
    lines = ["| test set | method | K | orientation_acc | direction8_acc | joint_acc@0.10 |",
             "|---|---|---|---|---|---|"]
    for test in tests:
        for method in ("stereo_grid", "stereo_depthcmp"):
            for k in sorted(k for t, m, k in rows if t == test and m == method):
                r = rows[(test, method, k)]
                lines.append(
                    f"| {test} | `{method}` | {k} | "
                    f"{metric_cell(s, r.get('human_orientation'), 'orientation_acc')} | "
                    f"{metric_cell(s, r.get('human_orientation'), 'direction8_acc')} | "
                    f"{metric_cell(s, r.get('human_joints'), 'joint_acc@0.10')} |")
        for (t, method), i in sorted(baselines.items()):
            if t == test:
                lines.append(f"| {test} | `{method}` | — | — | — | "
                             f"{metric_cell(s, i, 'joint_acc@0.10')} |")
    if sweep:
        lines += ["", "| `stereo_grid` grid (rows × cols) | test set | K | orientation_acc | "
                  "direction8_acc |", "|---|---|---|---|---|"]
        main_rows = [(main_grid, t, k, r["human_orientation"]) for (t, m, k), r in rows.items()
                     if m == "stereo_grid" and "human_orientation" in r
                     and any(t == st and k == sk for _, st, sk, _ in sweep)]
        for g, test, k, i in sorted(sweep + main_rows, key=lambda x: (x[1], x[2], x[0])):
            lines.append(f"| {g[0]} × {g[1]} | {test} | {k} | "
                         f"{metric_cell(s, i, 'orientation_acc')} | "
                         f"{metric_cell(s, i, 'direction8_acc')} |")
    lines += ["", "Value [95% bootstrap interval over test frames]. Chance: orientation_acc 1/K, "
              "direction8_acc 1/8.", s.machine_line("posebench bench --suite stereo")]
    return "\n".join(lines)


def table_correction_bench(overrides):
    """ms per skeleton of the correction methods on one thread (docs/methods_correction.md)."""
    s = Source("methods/bench_correction_result.json", overrides)
    lines = ["| method | ms per skeleton (1 thread) | msJE of its corrections (m) |",
             "|---|---|---|"]
    for method, key in (("vmf_correction", "vmf"), ("gdpm_correction", "gdpm"),
                        ("rfr_correction", "rfr"), ("ksys_nn", "ksys")):
        lines.append(f"| `{method}` | {fixed(s.get(key + '_ms_per_skeleton'), 2)} | "
                     f"{fixed(s.get('methods', method, 'msJE'), 3)} |")
    lines += ["", f"{s.get('test_skeletons')} test skeletons corrected after training on "
              f"{s.get('train_skeletons')} pairs of simulator estimates (uncorrected msJE "
              f"{fixed(s.get('es_msJE'), 3)} m); default parameters (T = 50, K = 16); the time "
              f"includes loading the model and writing the predictions.",
              s.machine_line(s.data.get("command", "posebench bench correction"),
                             f" (Predict timed on {s.get('threads')} thread)")]
    return "\n".join(lines)


# ---- fitting/bench_fit_result.json ------------------------------------------------------------


def table_fit_bench(overrides):
    s = Source("fitting/bench_fit_result.json", overrides)
    f = ("fitting",)
    lines = ["| fit | ms per frame (1 thread) | mean L-BFGS iterations | mean joint error (m) |",
             "|---|---|---|---|"]
    for key, what in (("fit", "L-BFGS on the correspondences"),
                      ("fit_icp", "then 10 articulated ICP alternations")):
        lines.append(f"| {what} | {fixed(s.get(*f, key + '_ms_per_frame'), 1)} | "
                     f"{fixed(s.get(*f, key + '_mean_lbfgs_iterations'), 0)} | "
                     f"{fixed(s.get(*f, key + '_mean_joint_error_m'), 4)} |")
    corr = s.get(*f, "mean_correspondences_per_frame")
    lines += ["", f"{s.get('frames')} test frames, {corr:.0f} true correspondences per frame on "
              f"average ({s.get(*f, 'max_correspondences_used')} used). `vitruvian_parts` and "
              f"`msig_corr` trained with the same parameters (`forest_params` of the file) on "
              f"the {s.get('train_frames')} training frames: "
              f"{fixed(s.get('forests', 'vitruvian_parts_train_s'), 1)} s and "
              f"{fixed(s.get('forests', 'msig_corr_train_s'), 1)} s, MSIG / PARTS = "
              f"{s.get('msig_over_parts_train_time'):.2f}× ({s.get('forests', 'forest_threads')} "
              f"threads).",
              s.machine_line(s.data.get("command", "posebench bench fit --json "
                                        "fitting/bench_fit_result.json"))]
    return "\n".join(lines)


TABLES = {
    "results_methods": table_results_methods,
    "results_suites": table_results_suites,
    "results_protocol": table_results_protocol,
    "results_pose_sources": table_results_pose_sources,
    "forest_bench": table_forest_bench,
    "render_bench": table_render_bench,
    "generate_bench": table_generate_bench,
    "results_msig": table_results_msig,
    "fit_bench": table_fit_bench,
    "results_pose_correction": table_results_pose_correction,
    "results_stereo": table_results_stereo,
    "correction_bench": table_correction_bench,
}


def regenerate(text, doc, overrides, errors):
    """The doc's text with every generated region rebuilt; (new text, [stale table names]).

    A table whose input is missing keeps its old text and adds its one-line message to errors.
    """
    out, stale, pos, open_name, open_end = [], [], 0, None, 0
    for m in MARKER.finditer(text):
        name, kind = m.group(1), m.group(2)
        if kind == "begin":
            if open_name is not None:
                raise TableError(f"{doc}: generated:{name} begins inside generated:{open_name}")
            if name not in TABLES:
                raise TableError(f"{doc}: unknown generated table '{name}' "
                                 f"(known: {', '.join(sorted(TABLES))})")
            out.append(text[pos:m.end()])
            open_name, open_end = name, m.end()
        else:
            if name != open_name:
                raise TableError(f"{doc}: generated:{name} ends without its begin marker")
            try:
                body = "\n" + TABLES[name](overrides) + "\n"
            except TableError as e:
                errors.append(f"{doc}: table '{name}': {e}")
                body = text[open_end:m.start()]
            if text[open_end:m.start()] != body:
                stale.append(name)
            out.append(body)
            pos, open_name = m.start(), None
    if open_name is not None:
        raise TableError(f"{doc}: generated:{open_name} has no end marker")
    out.append(text[pos:])
    return "".join(out), stale


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="change nothing; exit 1 if a generated table is out of date")
    parser.add_argument("--input", action="append", default=[], metavar="REL=PATH",
                        help="read the committed file REL from PATH instead")
    args = parser.parse_args()
    overrides = {}
    for item in args.input:
        rel, sep, path = item.partition("=")
        if not sep:
            parser.error(f"--input {item}: expected REL=PATH")
        overrides[rel] = path
    failed = False
    errors = []
    try:
        for path in sorted((ROOT / "docs").glob("*.md")):
            doc = path.relative_to(ROOT).as_posix()
            text = path.read_text(encoding="utf-8")
            new_text, stale = regenerate(text, doc, overrides, errors)
            if args.check:
                for name in stale:
                    print(f"{doc}: generated table '{name}' is out of date; "
                          f"run scripts/doc_tables.py", file=sys.stderr)
                    failed = True
            elif new_text != text:
                path.write_text(new_text, encoding="utf-8")
                print(f"{doc}: rewrote {', '.join(stale)}")
    except TableError as e:
        errors.append(str(e))
    for error in errors:
        print(f"doc_tables.py: {error}", file=sys.stderr)
    return 1 if failed or errors else 0


if __name__ == "__main__":
    sys.exit(main())
