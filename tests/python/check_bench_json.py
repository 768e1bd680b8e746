"""Runs `perilune bench --quick --json` and checks the JSON has the documented keys (no timing
assertions: machines are shared and noisy). Run: ctest -R bench_quick_json (pytest, PERILUNE_BINARY set)"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import perilune_binary  # noqa: E402


def test_bench_quick_json():
    with tempfile.NamedTemporaryFile(suffix=".json") as tmp:
        subprocess.run([perilune_binary(), "bench", "--quick", "--json", tmp.name], check=True, stdout=subprocess.DEVNULL)
        data = json.load(open(tmp.name))
    for key in ("gravity_ns_per_eval", "geographiclib_ns_per_eval"):
        assert set(data[key]) == {"20", "50", "100", "165"}, data[key]
        assert all(v > 0 for v in data[key].values())
    for key in ("integrator_evals_ratio_vs_odeint_rkf78", "surrogate_speedup_165", "surrogate_max_accel_error_mps2",
                "days_per_core_second", "parallel_efficiency", "peer_pipeline_ratio", "peak_rss_mb", "machine"):
        assert key in data, key
    # Every figure is measured now (the bench/ executables sit beside perilune in a build tree).
    for key in ("integrator_evals_ratio_vs_odeint_rkf78", "surrogate_speedup_165", "surrogate_max_accel_error_mps2",
                "peer_pipeline_ratio"):
        assert isinstance(data[key], (int, float)) and data[key] > 0, (key, data[key])
    assert set(data["days_per_core_second"]) == {"50", "165"}
    # Every timed ratio with the median and range of its repeats.
    for n, s in data["gravity_ratio_vs_geographiclib"].items():
        assert s["min"] <= s["median"] <= s["max"] and s["repeats"] >= 3, (n, s)
    for key in ("surrogate_speedup_165_spread", "peer_pipeline_ratio_spread"):
        s = data[key]
        assert s["min"] <= s["median"] <= s["max"] and s["repeats"] >= 3, (key, s)
    assert data["surrogate_speedup_165"] == data["surrogate_speedup_165_spread"]["median"]
    # The exact kernel against the hardware: a flop count, an achieved rate and the core's peak.
    assert data["gravity_flops_per_eval_165"] > 3e5
    assert 0 < data["gravity_gflops_165"] and data["core_peak_gflops"] > 0 and data["kernel_code_peak_gflops"] > 0
    # The block width the kernel runs at; on an AVX-512 core its 8 lanes against 4, timed and
    # compared bit for bit (a difference is a failure: the width must not change a result).
    assert data["gravity_kernel_lanes"] in (4, 8)
    if data["gravity_kernel_lanes"] == 8:
        s = data["gravity_lanes_speedup_165"]
        assert 0 < s["min"] <= s["median"] <= s["max"] and s["repeats"] >= 3, s
        assert data["gravity_lanes_bit_identical"] is True
        assert data["kernel_isa"] == "avx512"
    else:
        assert data["gravity_lanes_speedup_165"] is None and data["gravity_lanes_bit_identical"] is None
    s = data["gravity_peak_fraction_165"]  # null only on a core without AVX2 (no FMA loop to time)
    assert s is None or 0 < s["min"] <= s["median"] <= s["max"] and s["repeats"] >= 3, s
    assert "1" in data["parallel_efficiency"]
    # Maintained propagation, the same cell through both integrators in one run.
    for key in ("maintained_core_s_per_day", "maintained_core_s_per_day_rkf78", "maintained_speedup_vs_rkf78"):
        s = data[key]
        assert 0 < s["min"] <= s["median"] <= s["max"] and s["repeats"] >= 3, (key, s)
    print("bench JSON OK")
