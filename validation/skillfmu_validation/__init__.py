"""fmpy-driven co-simulation of the skillfmu FMUs against MuJoCo plants generated from robots/.

Run modules with `validation/` on the import path, e.g. from the repository root:
    PYTHONPATH=validation .venv/bin/python -m skillfmu_validation.run_all
"""
