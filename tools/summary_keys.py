#!/usr/bin/env python3
"""Prints the replay summary's measures for real recordings (tracker-formats.md, "Measures for real
recordings"), one markdown row per mode: `summary_keys.py NAME SUMMARY.json` (`make recordings`)."""
import json
import sys

KEYS = ["still_fraction", "hmd_jitter_m_per_s3", "lower_body_jitter_m_per_s3", "foot_speed_while_still_m_per_s",
        "foot_lifts_per_min_while_still", "foot_contact_fraction_while_still", "knee_bend_while_still_deg", "head_to_hmd_error_mean_m",
        "head_to_hmd_error_flicker_m", "hand_to_controller_error_mean_m", "nan_frames"]


def main(argv):
    if len(argv) != 3:
        sys.exit("usage: summary_keys.py NAME SUMMARY.json")
    name, path = argv[1], argv[2]
    with open(path) as f:
        summary = json.load(f)
    if name == "-":
        print("| recording | mode | " + " | ".join(KEYS) + " |")
        print("|---" * (len(KEYS) + 2) + "|")
        return
    for mode in ("streaming", "windowed"):
        if mode in summary:
            print("| %s | %s | %s |" % (name, mode, " | ".join(str(summary[mode].get(k)) for k in KEYS)))


if __name__ == "__main__":
    main(sys.argv)
