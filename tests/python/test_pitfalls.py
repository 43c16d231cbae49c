"""The exporter pitfalls of the foundation issue, checked on every packaged .fmu as an importer sees it."""

from __future__ import annotations

import ctypes
import zipfile

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2StepFinishedTYPE,
)


def test_capability_flags_and_naming(fmu_path):
    md = read_model_description(str(fmu_path))
    cs = md.coSimulation
    # The default (false) would oblige the FMU to allocate through the host's callbacks.
    assert cs.canNotUseMemoryManagementFunctions is True
    assert cs.canGetAndSetFMUstate is True and cs.canSerializeFMUstate is True
    assert cs.providesDirectionalDerivative is False
    assert md.variableNamingConvention == "structured"
    assert md.unitDefinitions, "UnitDefinitions must be declared"
    declared = {u.name for u in md.unitDefinitions}
    for v in md.modelVariables:
        if v.type == "Real":
            assert v.unit in declared, f"{v.name}: unit {v.unit!r} not declared"


def test_model_structure_lists_every_output_with_one_based_indices(fmu_path):
    md = read_model_description(str(fmu_path))
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    assert [u.variable for u in md.outputs] == outputs
    calculated = [v for v in outputs if v.initial in (None, "calculated", "approx")]
    assert [u.variable for u in md.initialUnknowns] == calculated
    # fmpy resolves indices 1-based; check the raw attribute too (0-based would point one off).
    with zipfile.ZipFile(fmu_path) as z:
        xml = z.read("modelDescription.xml").decode()
    first = md.modelVariables.index(outputs[0]) + 1
    assert f'<Unknown index="{first}"' in xml


def test_log_categories_are_the_standard_ones(fmu_path):
    md = read_model_description(str(fmu_path))
    names = set(md.logCategories and [c.name for c in md.logCategories])
    assert {"logStatusWarning", "logStatusError", "logStatusFatal", "logAll", "logEvents"} <= names


@pytest.fixture
def recorded_slave(fmu_path):
    """An instance whose logger records messages without formatting them: what a ctypes-based
    importer, which cannot read C varargs, receives."""
    md = read_model_description(str(fmu_path))
    unzipped = extract(str(fmu_path))
    messages = []

    def logger(env, name, status, category, message):
        messages.append((status, category.decode(), message.decode()))

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(lambda n, s: None)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(lambda p: None)
    callbacks.stepFinished = fmi2StepFinishedTYPE(0)
    slave = FMU2Slave(
        guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="pitfalls"
    )
    slave.instantiate(callbacks=callbacks, loggingOn=True)
    yield slave, md, messages
    slave.freeInstance()


def test_messages_reach_a_non_variadic_logger_verbatim(recorded_slave):
    slave, md, messages = recorded_slave
    category = ctypes.c_char_p(b"100%s%n")
    with pytest.raises(FMICallException) as refused:
        slave.fmi2SetDebugLogging(slave.component, 1, 1, ctypes.byref(category))
    assert refused.value.status == 3  # fmi2Error: unknown category
    text = [m for s, c, m in messages if c == "logStatusError"]
    assert text, messages
    # The format string carries the text itself with % doubled: no directive is left for printf
    # and a logger that prints the format shows the message, not "%s".
    assert 'unknown log category "100%%s%%n"' in text[-1], text[-1]
    assert text[-1] != "%s"


def test_inputs_set_while_instantiated_are_accepted(recorded_slave):
    slave, md, _ = recorded_slave
    inputs = [v for v in md.modelVariables if v.causality == "input" and v.type == "Real"]
    if not inputs:
        pytest.skip(f"{md.modelName} has no inputs (a signal source)")
    assert (
        slave.fmi2SetReal(
            slave.component, (ctypes.c_uint * 1)(inputs[0].valueReference), 1, (ctypes.c_double * 1)(0.25)
        )
        == 0
    )


def test_a_step_never_ends_ok_with_a_non_finite_output(fmu_file, capfd):
    """Issue 14's adversarial finding: CartesianDmp with nu = 1000 (finite, within its range) overflowed to
    NaN outputs after 54 steps, each with fmi2OK. Now the step that produces one is an fmi2Error naming it."""
    from skillfmu_validation.fmu_io import OpenFmu

    with OpenFmu(fmu_file("CartesianDmp"), "overflow", logging=True) as f:
        f.initialize(0.0, None, {})
        nu = [v.valueReference for v in f.md.modelVariables if v.name == "nu"]
        f.fmu.setReal(nu, [1000.0])
        with pytest.raises(FMICallException):
            for k in range(1000):
                f.fmu.doStep(k * 1e-3, 1e-3)
        assert 50 <= k < 1000, k  # measured: refused at step 54
        out = capfd.readouterr().out
        assert "is not finite" in out and "output '" in out, out[-400:]
        f.abort()
