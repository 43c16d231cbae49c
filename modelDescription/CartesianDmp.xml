<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="CartesianDmp"
  guid="{3b1c7e52-9a4d-4f0e-8c21-5d6e7f809a12}"
  description="Cartesian dynamic movement primitive: position, orientation and stiffness driven by one canonical system, learned from demonstrations (docs/methods.md A-D, G). A skill without a stiffness part streams K = the goal.K inputs, by default 500 N/m and 50 N.m/rad (AdmittanceFtc's K_ref defaults), not a limp 1"
  author="skillfmu"
  version="0.1.0"
  generationTool="skillfmu"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="CartesianDmp"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/></Unit>
    <Unit name="rad/s2"><BaseUnit rad="1" s="-2"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle calls (instantiate, set-up, initialization, terminate, reset), model loading"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="5.0" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="goal.p[1]" valueReference="1" causality="input" variability="continuous" description="Goal position x (base frame); used when goal_override is true">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.p[2]" valueReference="2" causality="input" variability="continuous" description="Goal position y (base frame); used when goal_override is true">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.p[3]" valueReference="3" causality="input" variability="continuous" description="Goal position z (base frame); used when goal_override is true">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.quat[1]" valueReference="4" causality="input" variability="continuous" description="Goal orientation quaternion w; used when goal_override is true (normalised; q and -q are the same goal)">
      <Real unit="1" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.quat[2]" valueReference="5" causality="input" variability="continuous" description="Goal orientation quaternion x; used when goal_override is true (normalised; q and -q are the same goal)">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.quat[3]" valueReference="6" causality="input" variability="continuous" description="Goal orientation quaternion y; used when goal_override is true (normalised; q and -q are the same goal)">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.quat[4]" valueReference="7" causality="input" variability="continuous" description="Goal orientation quaternion z; used when goal_override is true (normalised; q and -q are the same goal)">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.K[1]" valueReference="8" causality="input" variability="continuous" description="Goal stiffness 1; used when goal_override is true; streamed as K[1] when the skill has no stiffness part (default 500 N/m, AdmittanceFtc's K_ref[1] default)">
      <Real min="0.0" unit="N/m" start="500.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.K[2]" valueReference="9" causality="input" variability="continuous" description="Goal stiffness 2; used when goal_override is true; streamed as K[2] when the skill has no stiffness part (default 500 N/m, AdmittanceFtc's K_ref[2] default)">
      <Real min="0.0" unit="N/m" start="500.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.K[3]" valueReference="10" causality="input" variability="continuous" description="Goal stiffness 3; used when goal_override is true; streamed as K[3] when the skill has no stiffness part (default 500 N/m, AdmittanceFtc's K_ref[3] default)">
      <Real min="0.0" unit="N/m" start="500.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.K[4]" valueReference="11" causality="input" variability="continuous" description="Goal stiffness 4; used when goal_override is true; streamed as K[4] when the skill has no stiffness part (default 50 N.m/rad, AdmittanceFtc's K_ref[4] default)">
      <Real min="0.0" unit="N.m/rad" start="50.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.K[5]" valueReference="12" causality="input" variability="continuous" description="Goal stiffness 5; used when goal_override is true; streamed as K[5] when the skill has no stiffness part (default 50 N.m/rad, AdmittanceFtc's K_ref[5] default)">
      <Real min="0.0" unit="N.m/rad" start="50.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.K[6]" valueReference="13" causality="input" variability="continuous" description="Goal stiffness 6; used when goal_override is true; streamed as K[6] when the skill has no stiffness part (default 50 N.m/rad, AdmittanceFtc's K_ref[6] default)">
      <Real min="0.0" unit="N.m/rad" start="50.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal_override" valueReference="14" causality="input" variability="discrete" description="true: the goal inputs replace the demonstrated goal (docs/methods.md §A.6)">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="start.p[1]" valueReference="15" causality="input" variability="continuous" description="Start position x; used when start_override is true at the first step">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="start.p[2]" valueReference="16" causality="input" variability="continuous" description="Start position y; used when start_override is true at the first step">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="start.p[3]" valueReference="17" causality="input" variability="continuous" description="Start position z; used when start_override is true at the first step">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="start.quat[1]" valueReference="18" causality="input" variability="continuous" description="Start orientation quaternion w; used when start_override is true at the first step">
      <Real unit="1" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="start.quat[2]" valueReference="19" causality="input" variability="continuous" description="Start orientation quaternion x; used when start_override is true at the first step">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="start.quat[3]" valueReference="20" causality="input" variability="continuous" description="Start orientation quaternion y; used when start_override is true at the first step">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="start.quat[4]" valueReference="21" causality="input" variability="continuous" description="Start orientation quaternion z; used when start_override is true at the first step">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="start_override" valueReference="22" causality="input" variability="discrete" description="true at the first step: start from the start inputs (e.g. the robot's measured pose) instead of the demonstrated start">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="nu" valueReference="23" causality="input" variability="continuous" description="Speed factor (docs/methods.md §A.1, §D.1): 1 nominal, 0 stands still, negative runs backwards along the path">
      <Real unit="1" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="p[1]" valueReference="24" causality="output" variability="continuous" initial="calculated" description="Position x">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[2]" valueReference="25" causality="output" variability="continuous" initial="calculated" description="Position y">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[3]" valueReference="26" causality="output" variability="continuous" initial="calculated" description="Position z">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v[1]" valueReference="27" causality="output" variability="continuous" initial="calculated" description="Velocity x">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v[2]" valueReference="28" causality="output" variability="continuous" initial="calculated" description="Velocity y">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v[3]" valueReference="29" causality="output" variability="continuous" initial="calculated" description="Velocity z">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="a[1]" valueReference="30" causality="output" variability="continuous" initial="calculated" description="Acceleration x">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a[2]" valueReference="31" causality="output" variability="continuous" initial="calculated" description="Acceleration y">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="a[3]" valueReference="32" causality="output" variability="continuous" initial="calculated" description="Acceleration z">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="quat[1]" valueReference="33" causality="output" variability="continuous" initial="calculated" description="Orientation quaternion w (unit, sign-continuous)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="quat[2]" valueReference="34" causality="output" variability="continuous" initial="calculated" description="Orientation quaternion x (unit, sign-continuous)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="quat[3]" valueReference="35" causality="output" variability="continuous" initial="calculated" description="Orientation quaternion y (unit, sign-continuous)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="quat[4]" valueReference="36" causality="output" variability="continuous" initial="calculated" description="Orientation quaternion z (unit, sign-continuous)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="omega[1]" valueReference="37" causality="output" variability="continuous" initial="calculated" description="Angular velocity x (base frame)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[2]" valueReference="38" causality="output" variability="continuous" initial="calculated" description="Angular velocity y (base frame)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[3]" valueReference="39" causality="output" variability="continuous" initial="calculated" description="Angular velocity z (base frame)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omegadot[1]" valueReference="40" causality="output" variability="continuous" initial="calculated" description="Angular acceleration x (base frame)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="omegadot[2]" valueReference="41" causality="output" variability="continuous" initial="calculated" description="Angular acceleration y (base frame)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="omegadot[3]" valueReference="42" causality="output" variability="continuous" initial="calculated" description="Angular acceleration z (base frame)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="K[1]" valueReference="43" causality="output" variability="continuous" initial="calculated" description="Diagonal Cartesian stiffness 1 (translational), > 0">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[2]" valueReference="44" causality="output" variability="continuous" initial="calculated" description="Diagonal Cartesian stiffness 2 (translational), > 0">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[3]" valueReference="45" causality="output" variability="continuous" initial="calculated" description="Diagonal Cartesian stiffness 3 (translational), > 0">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[4]" valueReference="46" causality="output" variability="continuous" initial="calculated" description="Diagonal Cartesian stiffness 4 (rotational), > 0">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[5]" valueReference="47" causality="output" variability="continuous" initial="calculated" description="Diagonal Cartesian stiffness 5 (rotational), > 0">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[6]" valueReference="48" causality="output" variability="continuous" initial="calculated" description="Diagonal Cartesian stiffness 6 (rotational), > 0">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="phase" valueReference="49" causality="output" variability="continuous" initial="calculated" description="Canonical phase x (docs/methods.md §A.1), 1 at the start, decays towards 0; stays 1 while a reversed motion runs on past the start">
      <Real min="0.0" max="1.0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="done" valueReference="50" causality="output" variability="discrete" initial="calculated" description="true once the phase is below the model's end threshold and the motion has settled">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="tau_scale" valueReference="51" causality="parameter" variability="tunable" initial="exact" description="Temporal scaling: tau = tau_scale times the demonstration's duration (docs/methods.md §A.6)">
      <Real min="0.001" unit="1" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="model" valueReference="52" causality="parameter" variability="fixed" initial="exact" description="Learned skill model file; empty: resources/model.json of this FMU; a regular file of at most 64 MiB">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="dt_internal" valueReference="53" causality="parameter" variability="fixed" initial="exact" description="Internal integration step (RK4, docs/methods.md §A.5); communication steps are divided into steps of at most this length; one fmi2DoStep takes at most 100000 internal steps (h up to 100000 dt_internal, 100 s at 1 ms), a longer step is refused">
      <Real min="1e-06" unit="s" start="0.001"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
