"""The project's tools around abs-sim (docs/campaign.md, docs/comparison.md, docs/tuning.md,
docs/performance.md), one package installed into build/pyvenv by cmake/install-deps.sh:

    sim            the one abs-sim runner and TOML writer; abs-sim --describe (algorithms, Table 1)
    campaign       abs-campaign: the dispersion campaign (generator, Dask engine, summary, replay, table)
    campaign_stop  one campaign stop: run, judge, shrink
    compare        abs-compare: the paper's Section 4 comparison
    plots          abs-plots: the plots of one run
    tune           abs-tune: the gains' sensitivity
    fault_sweep    abs-fault-sweep: every fault kind on every sensor, on six runways
    bench_sim, bench_campaign   abs-bench-sim, abs-bench-campaign: the benchmarks

Each is also `build/pyvenv/bin/python -m abs_tools.NAME`.
"""
