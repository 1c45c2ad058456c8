"""Writes a comparison's outputs: CSV of trials, Markdown summary, plots, filmstrips."""
import csv
import math

from sake_sim.orchestration import metrics as M

SUMMARY_KEYS = ("slip_mm", "creep_mm", "tilt_deg", "pushed_mm", "max_penetration_mm", "jitter_rms",
                "closing_time", "real_time_factor", "steps_per_s")
CSV_KEYS = ("variant", "object", "seed", "engine", "palm_clearance", "held", "released", "lifted_mm", "slip_mm",
            "creep_mm", "tilt_deg", "pushed_mm", "grasp_time", "max_penetration_mm", "jitter_rms", "closing_time",
            "close_stalled", "final_closure", "joints_after_hold", "steps", "steps_per_s",
            "real_time_factor", "error")
#: Filmstrip frames: (stage, fraction through that stage).
FRAMES = (("open", 1.0), ("close", 0.4), ("close", 1.0), ("lift", 1.0), ("shake", 0.5),
          ("release", 1.0))


def _fmt(v):
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return "%.4g" % v
    if isinstance(v, (tuple, list)):
        return " ".join("%.3f" % x for x in v)
    return "" if v is None else str(v)


def write_csv(trials, path):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(CSV_KEYS)
        for t in trials:
            w.writerow([_fmt(t.get(k)) for k in CSV_KEYS])


def groups(trials):
    out = {}
    for t in trials:
        out.setdefault((t["variant"], t["object"]), []).append(t)
    return out


def summary_markdown(trials):
    lines = ["| variant | object | trials | held | slip (mm) | creep 10 s (mm) | tilt (deg) "
             "| pushed (mm) | max pen. (mm) | jitter (rad/s) | close (s) | x real time |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for (variant, obj), ts in sorted(groups(trials).items()):
        a = M.aggregate(ts, SUMMARY_KEYS)

        def ms(k, digits=1):
            m, s = a[k]
            return "n/a" if math.isnan(m) else "%.*f ± %.*f" % (digits, m, digits, s)

        errors = sum(1 for t in ts if t.get("error"))
        held = "%d/%d" % (sum(1 for t in ts if t.get("held")), len(ts))
        if errors:
            held += " (%d diverged)" % errors
        lines.append("| %s | %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %.1f |" % (
            variant, obj, len(ts), held, ms("slip_mm"), ms("creep_mm"), ms("tilt_deg"),
            ms("pushed_mm", 2),
            ms("max_penetration_mm", 2), ms("jitter_rms", 3), ms("closing_time", 2),
            a["real_time_factor"][0]))
    return "\n".join(lines) + "\n"


def plot_metrics(trials, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    g = groups(trials)
    variants = sorted({v for v, _ in g})
    objects = sorted({o for _, o in g})
    panels = (("success rate", None), ("slip_mm", "slip relative to palm (mm)"),
              ("creep_mm", "creep over the 10 s lifted hold (mm)"),
              ("tilt_deg", "object rotation in the grasp (deg)"),
              ("max_penetration_mm", "largest penetration (mm)"),
              ("jitter_rms", "finger jitter while holding (rad/s RMS)"),
              ("pushed_mm", "pushed until both fingers press (mm)"),
              ("closing_time", "closing time (s)"),
              ("real_time_factor", "x real time (one core)"))
    fig, axes = plt.subplots(3, 3, figsize=(16, 11))
    width = 0.8 / max(len(variants), 1)
    for ax, (key, title) in zip(axes.flat, panels):
        for i, v in enumerate(variants):
            vals, errs = [], []
            for o in objects:
                ts = g.get((v, o), [])
                a = M.aggregate(ts, SUMMARY_KEYS)
                if key == "success rate":
                    vals.append(a["success_rate"] if ts else math.nan)
                    errs.append(0.0)
                else:
                    vals.append(a[key][0])
                    errs.append(a[key][1])
            xs = [k + (i - (len(variants) - 1) / 2) * width for k in range(len(objects))]
            ax.bar(xs, vals, width, yerr=errs, label=v, capsize=2)
        ax.set_xticks(range(len(objects)))
        ax.set_xticklabels(objects, rotation=20, fontsize=8)
        ax.set_title(title or key)
    axes.flat[0].legend(fontsize=8)
    fig.suptitle("sake_sim engine comparison: the paper's grasp sequence, per object")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def filmstrip(rec, obj, path, label):
    """Pictures of one recorded grasp, drawn from its poses (like the paper's Fig. 1)."""
    from PIL import Image, ImageDraw

    from sake_sim.backends.bullet import PoseRenderer
    from sake_sim.scenes.named import scene_for

    scene = scene_for(obj, palm_clearance=rec.palm_clearance)
    name = scene.target
    renderer = PoseRenderer(scene, model=rec.model, mount=rec.mount)
    tiles = []
    for stage, frac in FRAMES:
        rows = [r for r in rec.rows if r["stage"] == stage]
        if not rows:
            continue
        r = rows[min(int(frac * (len(rows) - 1)), len(rows) - 1)]
        objects = {name: (r["object"], r["object_orientation"])} if "object" in r else {}
        rgb = renderer.draw(r["q"], r["mount"], objects)
        img = Image.fromarray(rgb, "RGB")
        ImageDraw.Draw(img).text((6, 6), "%s  t=%.2f s" % (stage, r["t"]), fill=(0, 0, 0))
        tiles.append(img)
    renderer.close()
    strip = Image.new("RGB", (sum(t.width for t in tiles), tiles[0].height + 18), "white")
    x = 0
    for t in tiles:
        strip.paste(t, (x, 18))
        x += t.width
    ImageDraw.Draw(strip).text((6, 3), label, fill=(0, 0, 0))
    strip.save(path)
