"""fmpy-driven co-simulation of the skillfmu FMUs against MuJoCo plants generated from robots/.

Installed editable into .venv by `cargo xtask venv`; from the repository root:
    .venv/bin/python -m skillfmu_validation.run_all [--full]
"""
