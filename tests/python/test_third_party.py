"""Third-party checks of every packaged FMU (target/fmu/*.fmu): fmu-manipulation-toolbox's `fmutool -check`.

`fmutool -input X.fmu -check` (fmu-manipulation-toolbox 2.0, pinned in requirements.txt) runs the checkers of
`fmu_manipulation_toolbox.checker.get_checkers()` on the FMU's modelDescription.xml and exits with an error
when any of them logs a record of level ERROR or above (cli/fmutool.py, `ErrorCounter`). The test runs the
same checkers through the same API in-process (0.45 s per FMU as a console script, most of it the import):

- "FMU Generic Conformity Checks": the modelDescription.xml against the FMI 2.0 XSD schema, every violation;
- "FMU Semantic Checks": the FMI 2.0.5 rules the schema cannot express (§2.2.7 causality/variability/initial/
  start combinations, unique names, §2.2.8 ModelStructure indices, dependencies and the <Outputs> list).

Measured on the 12 FMUs of 2026-12-20: 0 errors and 0 warnings each (the only records are the two INFO
lines "This FMU seems to be compliant with FMI-2.0." and "No semantic error against the FMI-2 standard."),
so the test asserts no record of level WARNING or above as well.
"""

from __future__ import annotations

import logging

from fmu_manipulation_toolbox.checker import OperationGenericCheck, OperationSemanticCheck, get_checkers
from fmu_manipulation_toolbox.operations import FMU


class Records(logging.Handler):
    """Every record of the toolbox's logger at WARNING or above, as (level name, message)."""

    def __init__(self):
        super().__init__(level=logging.WARNING)
        self.records: list[tuple[str, str]] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.records.append((record.levelname, record.getMessage()))


def test_fmutool_check(fmu_path):
    checkers = [checker() for checker in get_checkers()]
    kinds = {type(c) for c in checkers}
    assert {OperationGenericCheck, OperationSemanticCheck} <= kinds, f"fmutool's checkers changed: {kinds}"
    logger = logging.getLogger("fmu_manipulation_toolbox")
    found = Records()
    logger.addHandler(found)
    try:
        with FMU(str(fmu_path)) as fmu:
            for checker in checkers:
                fmu.apply_operation(checker, None)
    finally:
        logger.removeHandler(found)
    assert not found.records, f"fmutool -check on {fmu_path.name}: " + "; ".join(f"{l}: {m}" for l, m in found.records)
    generic = next(c for c in checkers if isinstance(c, OperationGenericCheck))
    semantic = next(c for c in checkers if isinstance(c, OperationSemanticCheck))
    # Evidence that the checks ran, not only that nothing was logged.
    assert generic.compliant_with_version == "2.0", f"{fmu_path.name}: not validated against the FMI 2.0 schema"
    assert semantic.errors == [], f"{fmu_path.name}: {semantic.errors}"
