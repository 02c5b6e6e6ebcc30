"""The project's tools around abs-sim (docs/campaign.md, docs/comparison.md, docs/tuning.md,
docs/performance.md), one package installed into build/pyvenv by cmake/install-deps.sh:

    sim            the one abs-sim runner and TOML writer; abs-sim --describe (algorithms, Table 1)
    campaign       abs-campaign: the dispersion campaign's engine (Dask), its run, replay and table commands
    campaign_file  the campaign file: schema, loader, the draws' constants, the abs-sim it describes
    campaign_generate  one stop's scenario and parameters from (file, seed, stop)
    campaign_report    the summary, its plots, the markdown tables
    campaign_stop  one campaign stop: run, judge, shrink
    compare        abs-compare: the paper's Section 4 comparison
    plots          abs-plots: the plots of one run
    tune           abs-tune: the gains' sensitivity
    fault_sweep    abs-fault-sweep: every fault kind on every sensor, on six runways
    bench_sim, bench_campaign   abs-bench-sim, abs-bench-campaign: the benchmarks

Each is also `build/pyvenv/bin/python -m abs_tools.NAME`.
"""
