#!/usr/bin/env python3
"""`make bench-mono`'s report: the JSON lines GeoPose.MonoBench printed under .NET and under Mono
-> Documentation~/benchmarks-mono.md. Refuses a run whose model failed (the pipeline would have held
the pose cheaply) or whose two runtimes did not compute the same pose."""
import json
import platform
import sys


def main(results, out):
    rows = [json.loads(line) for line in open(results) if line.strip()]
    by = {(r["mode"], r["runtime"]): r for r in rows}
    lines = ["# The managed backend under Mono and .NET",
             "",
             "Command: `make bench-mono` (GeoPose.MonoBench: the avatar driver's whole frame, Submit + Update, "
             "over Tests/Data~/replay.csv with the shipped weights, one avatar; the same source and the same "
             "netstandard2.1 build of Runtime/Core, the IL Unity compiles, under both runtimes, one after the "
             "other in one command; medians of batches of about 50 ms).",
             f"Machine: {platform.machine()}, {platform.system()}; .NET {by[('streaming', 'dotnet')]['version']}, "
             f"Debian's Mono {by[('streaming', 'mono')]['version']} (SGen GC; Unity's Editor and Mono players run "
             "Unity's own Mono build, so this is a proxy for them, not a measurement of Unity).",
             "",
             "| mode | .NET ms per frame | Mono ms per frame | Mono / .NET |",
             "|---|---|---|---|"]
    for mode in ("streaming", "windowed"):
        d, m = by[(mode, "dotnet")], by[(mode, "mono")]
        for r in (d, m):
            if r["model_errors"] or not r["model_calls"]:
                raise SystemExit(f"{results}: {r['runtime']} {mode}: {r['model_errors']} of {r['model_calls']} model calls failed")
        drift = max(abs(a - b) for a, b in zip(d["last_eye_point"], m["last_eye_point"]))
        if drift > 1e-4:
            raise SystemExit(f"{results}: {mode}: the runtimes' poses differ by {drift} m")
        lines.append(f"| {mode} | {d['ms_per_frame_median']:.3f} | {m['ms_per_frame_median']:.3f} | "
                     f"{m['ms_per_frame_median'] / d['ms_per_frame_median']:.0f}x |")
    lines += ["",
              "Both runtimes computed the same pose (the eye point after the whole recording agrees within 1e-4 m) "
              "and no model call failed. The managed backend's kernels are written for .NET's JIT (`Vector<float>`, "
              "aggressive inlining); under Mono the same IL is this many times slower, so in the Editor and in Mono "
              "players prefer the Inference Engine backend, or build the player with IL2CPP (not measured here).",
              ""]
    open(out, "w").write("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main(*sys.argv[1:3])
