#!/usr/bin/env python3
"""softao against the llvmpipe peer on one view, interleaved in one run.

The machines are shared and noisy, so every configuration runs once per round, rounds
alternate, and the table reports the median over rounds of each run's own median frame
(--repeat). Ratios are llvmpipe's time over softao's, per stage. No shaded image is asked
for (the peer has no shading pass), so both frames are raster + AO + blur; --shade adds
`-o` to the softao runs.

  benchmarks/side_by_side.py --softao build/release/viewer/softao \
      --peer build-llvmpipe/llvmpipe_hbao --rounds 3 [--config NAME=FLAGS ...]

Without --config it runs the peer and softao at the contract's defaults (AVX2, full
resolution), with AVX-512, and with AVX-512 at half and quarter AO resolution. --baseline
BINARY runs every softao config with a second build too, alternated in the same rounds, so a
change is judged against its predecessor under the same machine conditions.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

SPONZA_VIEW = ("../shared/scenes/sponza/sponza.glb --size 1920x1080 "
               "--eye 15.4646,4.3879,0.4524 --target 5.6934,6.3645,-0.3338 "
               "--fov 45 --near 0.01 --far 50 --radius 0.5")
COMMON = "--directions 8 --steps 6 --blur bilateral --threads 2"
STAGES = ["raster_ms", "ao_ms", "blur_ms", "shade_ms", "frame_ms"]
SOFTAO_CONFIGS = [
    ("softao avx2 full", ""),
    ("softao avx512 full", "--simd avx512"),
    ("softao avx512 half", "--simd avx512 --ao-resolution half"),
    ("softao avx512 quarter", "--simd avx512 --ao-resolution quarter"),
]


def run(binary, flags, env, workdir, shade):
    stats = os.path.join(workdir, "stats.json")
    softao = "softao" in os.path.basename(binary)
    command = [binary] + (["render"] if softao else [])
    command += flags.split() + ["--stats-json", stats]
    if shade and softao:
        command += ["-o", os.path.join(workdir, "frame.ppm")]
    result = subprocess.run(command, env=env, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"side_by_side: {' '.join(command)} failed: {result.stderr.strip()}")
    with open(stats) as f:
        data = json.load(f)
    return {stage: float(data.get(stage, 0.0)) for stage in STAGES}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--softao", required=True)
    parser.add_argument("--peer", help="llvmpipe_hbao binary (left out when missing)")
    parser.add_argument("--view", default=SPONZA_VIEW)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--shade", action="store_true", help="softao also shades (-o)")
    parser.add_argument("--config", action="append", default=[],
                        help="NAME=FLAGS for softao, replacing the default set")
    parser.add_argument("--baseline", help="a second softao binary (say, the last commit's), "
                        "run with every softao config in the same rounds")
    args = parser.parse_args()

    base = f"{args.view} {COMMON} --repeat {args.repeat}"
    configs = []
    if args.peer:
        configs.append(("llvmpipe", args.peer, base))
    softao_configs = [tuple(c.split("=", 1)) for c in args.config] or SOFTAO_CONFIGS
    for name, flags in softao_configs:
        configs.append((name, args.softao, f"{base} {flags}"))
        if args.baseline:
            configs.append((f"{name} (baseline)", args.baseline, f"{base} {flags}"))

    env = dict(os.environ, LP_NUM_THREADS="2")
    samples = {name: {stage: [] for stage in STAGES} for name, _, _ in configs}
    with tempfile.TemporaryDirectory() as workdir:
        for round_index in range(args.rounds):
            for name, binary, flags in configs:
                for stage, value in run(binary, flags, env, workdir, args.shade).items():
                    samples[name][stage].append(value)
            print(f"round {round_index + 1}/{args.rounds} done, load {os.getloadavg()[0]:.2f}",
                  file=sys.stderr)

    medians = {name: {s: statistics.median(v) for s, v in stages.items()}
               for name, stages in samples.items()}
    print("| median of %d rounds, ms | %s |" % (args.rounds, " | ".join(
        s.replace("_ms", "") for s in STAGES)))
    print("| --- |" + " --- |" * len(STAGES))
    for name, _, _ in configs:
        cells = []
        for stage in STAGES:
            value = medians[name][stage]
            cell = f"{value:.1f}"
            if args.peer and name != "llvmpipe" and value > 0 and stage != "shade_ms":
                cell += f" ({medians['llvmpipe'][stage] / value:.1f}×)"
            cells.append(cell)
        print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
