<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="BimanualDmp"
  guid="{9d2e4f61-7b3a-4c58-a1e0-6f2b8c7d5e34}"
  description="Bimanual speed-scaled DMP: absolute and relative coordinates of two arms on one phase and one speed factor, streaming both arms' poses, velocities and accelerations (docs/methods.md D, E.1-E.2)"
  author="skillfmu"
  version="0.1.0"
  generationTool="skillfmu"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="BimanualDmp"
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
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle calls (instantiate, set-up, initialization, terminate, reset), model loading"/>
    <Category name="logStatusWarning" description="Warnings, e.g. the relative rotation approaching 180 degrees"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="5.0" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="goal.abs.p[1]" valueReference="1" causality="input" variability="continuous" description="Goal absolute position x (docs/methods.md E.1); used when goal_override is true">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.abs.p[2]" valueReference="2" causality="input" variability="continuous" description="Goal absolute position y (docs/methods.md E.1); used when goal_override is true">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.abs.p[3]" valueReference="3" causality="input" variability="continuous" description="Goal absolute position z (docs/methods.md E.1); used when goal_override is true">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.abs.quat[1]" valueReference="4" causality="input" variability="continuous" description="Goal absolute orientation quaternion w; used when goal_override is true">
      <Real unit="1" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.abs.quat[2]" valueReference="5" causality="input" variability="continuous" description="Goal absolute orientation quaternion x; used when goal_override is true">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.abs.quat[3]" valueReference="6" causality="input" variability="continuous" description="Goal absolute orientation quaternion y; used when goal_override is true">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.abs.quat[4]" valueReference="7" causality="input" variability="continuous" description="Goal absolute orientation quaternion z; used when goal_override is true">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.rel.p[1]" valueReference="8" causality="input" variability="continuous" description="Goal relative position x (docs/methods.md E.1); used when goal_override is true">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.rel.p[2]" valueReference="9" causality="input" variability="continuous" description="Goal relative position y (docs/methods.md E.1); used when goal_override is true">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.rel.p[3]" valueReference="10" causality="input" variability="continuous" description="Goal relative position z (docs/methods.md E.1); used when goal_override is true">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.rel.quat[1]" valueReference="11" causality="input" variability="continuous" description="Goal relative orientation quaternion w; used when goal_override is true">
      <Real unit="1" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.rel.quat[2]" valueReference="12" causality="input" variability="continuous" description="Goal relative orientation quaternion x; used when goal_override is true">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.rel.quat[3]" valueReference="13" causality="input" variability="continuous" description="Goal relative orientation quaternion y; used when goal_override is true">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal.rel.quat[4]" valueReference="14" causality="input" variability="continuous" description="Goal relative orientation quaternion z; used when goal_override is true">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="goal_override" valueReference="15" causality="input" variability="discrete" description="true: the goal inputs replace the demonstrated absolute and relative goals (docs/methods.md A.6)">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="nu" valueReference="16" causality="input" variability="continuous" description="Speed factor of both arms (docs/methods.md D.1): 1 nominal, 0 stands still, negative retraces the path backwards; held over each step and passed through the first-order filter nu_filter, whose derivative the streamed accelerations contain">
      <Real unit="1" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.p[1]" valueReference="17" causality="output" variability="continuous" initial="calculated" description="arm 1 position x">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.p[2]" valueReference="18" causality="output" variability="continuous" initial="calculated" description="arm 1 position y">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.p[3]" valueReference="19" causality="output" variability="continuous" initial="calculated" description="arm 1 position z">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.quat[1]" valueReference="20" causality="output" variability="continuous" initial="calculated" description="arm 1 orientation quaternion w">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.quat[2]" valueReference="21" causality="output" variability="continuous" initial="calculated" description="arm 1 orientation quaternion x">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.quat[3]" valueReference="22" causality="output" variability="continuous" initial="calculated" description="arm 1 orientation quaternion y">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.quat[4]" valueReference="23" causality="output" variability="continuous" initial="calculated" description="arm 1 orientation quaternion z">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.v[1]" valueReference="24" causality="output" variability="continuous" initial="calculated" description="arm 1 velocity x">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.v[2]" valueReference="25" causality="output" variability="continuous" initial="calculated" description="arm 1 velocity y">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.v[3]" valueReference="26" causality="output" variability="continuous" initial="calculated" description="arm 1 velocity z">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.omega[1]" valueReference="27" causality="output" variability="continuous" initial="calculated" description="arm 1 angular velocity (base frame) x">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.omega[2]" valueReference="28" causality="output" variability="continuous" initial="calculated" description="arm 1 angular velocity (base frame) y">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.omega[3]" valueReference="29" causality="output" variability="continuous" initial="calculated" description="arm 1 angular velocity (base frame) z">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.a[1]" valueReference="30" causality="output" variability="continuous" initial="calculated" description="arm 1 acceleration x">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.a[2]" valueReference="31" causality="output" variability="continuous" initial="calculated" description="arm 1 acceleration y">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.a[3]" valueReference="32" causality="output" variability="continuous" initial="calculated" description="arm 1 acceleration z">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.omegadot[1]" valueReference="33" causality="output" variability="continuous" initial="calculated" description="arm 1 angular acceleration (base frame) x">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.omegadot[2]" valueReference="34" causality="output" variability="continuous" initial="calculated" description="arm 1 angular acceleration (base frame) y">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.omegadot[3]" valueReference="35" causality="output" variability="continuous" initial="calculated" description="arm 1 angular acceleration (base frame) z">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.p[1]" valueReference="36" causality="output" variability="continuous" initial="calculated" description="arm 2 position x">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.p[2]" valueReference="37" causality="output" variability="continuous" initial="calculated" description="arm 2 position y">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.p[3]" valueReference="38" causality="output" variability="continuous" initial="calculated" description="arm 2 position z">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.quat[1]" valueReference="39" causality="output" variability="continuous" initial="calculated" description="arm 2 orientation quaternion w">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.quat[2]" valueReference="40" causality="output" variability="continuous" initial="calculated" description="arm 2 orientation quaternion x">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.quat[3]" valueReference="41" causality="output" variability="continuous" initial="calculated" description="arm 2 orientation quaternion y">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.quat[4]" valueReference="42" causality="output" variability="continuous" initial="calculated" description="arm 2 orientation quaternion z">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.v[1]" valueReference="43" causality="output" variability="continuous" initial="calculated" description="arm 2 velocity x">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.v[2]" valueReference="44" causality="output" variability="continuous" initial="calculated" description="arm 2 velocity y">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.v[3]" valueReference="45" causality="output" variability="continuous" initial="calculated" description="arm 2 velocity z">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.omega[1]" valueReference="46" causality="output" variability="continuous" initial="calculated" description="arm 2 angular velocity (base frame) x">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.omega[2]" valueReference="47" causality="output" variability="continuous" initial="calculated" description="arm 2 angular velocity (base frame) y">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.omega[3]" valueReference="48" causality="output" variability="continuous" initial="calculated" description="arm 2 angular velocity (base frame) z">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.a[1]" valueReference="49" causality="output" variability="continuous" initial="calculated" description="arm 2 acceleration x">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.a[2]" valueReference="50" causality="output" variability="continuous" initial="calculated" description="arm 2 acceleration y">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.a[3]" valueReference="51" causality="output" variability="continuous" initial="calculated" description="arm 2 acceleration z">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.omegadot[1]" valueReference="52" causality="output" variability="continuous" initial="calculated" description="arm 2 angular acceleration (base frame) x">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.omegadot[2]" valueReference="53" causality="output" variability="continuous" initial="calculated" description="arm 2 angular acceleration (base frame) y">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.omegadot[3]" valueReference="54" causality="output" variability="continuous" initial="calculated" description="arm 2 angular acceleration (base frame) z">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="abs.p[1]" valueReference="55" causality="output" variability="continuous" initial="calculated" description="absolute coordinates position x">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="abs.p[2]" valueReference="56" causality="output" variability="continuous" initial="calculated" description="absolute coordinates position y">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="abs.p[3]" valueReference="57" causality="output" variability="continuous" initial="calculated" description="absolute coordinates position z">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="abs.quat[1]" valueReference="58" causality="output" variability="continuous" initial="calculated" description="absolute coordinates orientation quaternion w">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="abs.quat[2]" valueReference="59" causality="output" variability="continuous" initial="calculated" description="absolute coordinates orientation quaternion x">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="abs.quat[3]" valueReference="60" causality="output" variability="continuous" initial="calculated" description="absolute coordinates orientation quaternion y">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="abs.quat[4]" valueReference="61" causality="output" variability="continuous" initial="calculated" description="absolute coordinates orientation quaternion z">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="abs.v[1]" valueReference="62" causality="output" variability="continuous" initial="calculated" description="absolute coordinates velocity x">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="abs.v[2]" valueReference="63" causality="output" variability="continuous" initial="calculated" description="absolute coordinates velocity y">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="abs.v[3]" valueReference="64" causality="output" variability="continuous" initial="calculated" description="absolute coordinates velocity z">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="abs.omega[1]" valueReference="65" causality="output" variability="continuous" initial="calculated" description="absolute coordinates angular velocity (base frame) x">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="abs.omega[2]" valueReference="66" causality="output" variability="continuous" initial="calculated" description="absolute coordinates angular velocity (base frame) y">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="abs.omega[3]" valueReference="67" causality="output" variability="continuous" initial="calculated" description="absolute coordinates angular velocity (base frame) z">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="abs.a[1]" valueReference="68" causality="output" variability="continuous" initial="calculated" description="absolute coordinates acceleration x">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="abs.a[2]" valueReference="69" causality="output" variability="continuous" initial="calculated" description="absolute coordinates acceleration y">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="abs.a[3]" valueReference="70" causality="output" variability="continuous" initial="calculated" description="absolute coordinates acceleration z">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="abs.omegadot[1]" valueReference="71" causality="output" variability="continuous" initial="calculated" description="absolute coordinates angular acceleration (base frame) x">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="abs.omegadot[2]" valueReference="72" causality="output" variability="continuous" initial="calculated" description="absolute coordinates angular acceleration (base frame) y">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="abs.omegadot[3]" valueReference="73" causality="output" variability="continuous" initial="calculated" description="absolute coordinates angular acceleration (base frame) z">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="rel.p[1]" valueReference="74" causality="output" variability="continuous" initial="calculated" description="relative coordinates position x (relative: in the absolute frame, docs/methods.md E.2)">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="rel.p[2]" valueReference="75" causality="output" variability="continuous" initial="calculated" description="relative coordinates position y (relative: in the absolute frame, docs/methods.md E.2)">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="rel.p[3]" valueReference="76" causality="output" variability="continuous" initial="calculated" description="relative coordinates position z (relative: in the absolute frame, docs/methods.md E.2)">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="rel.quat[1]" valueReference="77" causality="output" variability="continuous" initial="calculated" description="relative coordinates orientation quaternion w">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="rel.quat[2]" valueReference="78" causality="output" variability="continuous" initial="calculated" description="relative coordinates orientation quaternion x">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="rel.quat[3]" valueReference="79" causality="output" variability="continuous" initial="calculated" description="relative coordinates orientation quaternion y">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="rel.quat[4]" valueReference="80" causality="output" variability="continuous" initial="calculated" description="relative coordinates orientation quaternion z">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="rel.v[1]" valueReference="81" causality="output" variability="continuous" initial="calculated" description="relative coordinates velocity x (relative: in the absolute frame, docs/methods.md E.2)">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="rel.v[2]" valueReference="82" causality="output" variability="continuous" initial="calculated" description="relative coordinates velocity y (relative: in the absolute frame, docs/methods.md E.2)">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="rel.v[3]" valueReference="83" causality="output" variability="continuous" initial="calculated" description="relative coordinates velocity z (relative: in the absolute frame, docs/methods.md E.2)">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="rel.omega[1]" valueReference="84" causality="output" variability="continuous" initial="calculated" description="relative coordinates angular velocity (base frame) x (relative: in the absolute frame, docs/methods.md E.2)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rel.omega[2]" valueReference="85" causality="output" variability="continuous" initial="calculated" description="relative coordinates angular velocity (base frame) y (relative: in the absolute frame, docs/methods.md E.2)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rel.omega[3]" valueReference="86" causality="output" variability="continuous" initial="calculated" description="relative coordinates angular velocity (base frame) z (relative: in the absolute frame, docs/methods.md E.2)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rel.a[1]" valueReference="87" causality="output" variability="continuous" initial="calculated" description="relative coordinates acceleration x (relative: in the absolute frame, docs/methods.md E.2)">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="rel.a[2]" valueReference="88" causality="output" variability="continuous" initial="calculated" description="relative coordinates acceleration y (relative: in the absolute frame, docs/methods.md E.2)">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="rel.a[3]" valueReference="89" causality="output" variability="continuous" initial="calculated" description="relative coordinates acceleration z (relative: in the absolute frame, docs/methods.md E.2)">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="rel.omegadot[1]" valueReference="90" causality="output" variability="continuous" initial="calculated" description="relative coordinates angular acceleration (base frame) x (relative: in the absolute frame, docs/methods.md E.2)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="rel.omegadot[2]" valueReference="91" causality="output" variability="continuous" initial="calculated" description="relative coordinates angular acceleration (base frame) y (relative: in the absolute frame, docs/methods.md E.2)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="rel.omegadot[3]" valueReference="92" causality="output" variability="continuous" initial="calculated" description="relative coordinates angular acceleration (base frame) z (relative: in the absolute frame, docs/methods.md E.2)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="phase" valueReference="93" causality="output" variability="continuous" initial="calculated" description="Forward canonical phase x (docs/methods.md A.1, D.1) in [0, 1]: 1 at the start, decays towards 0; stays 1 while a reversed motion runs on past the start">
      <Real min="0.0" max="1.0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="done" valueReference="94" causality="output" variability="discrete" initial="calculated" description="true once the forward phase is below x(tau) and the motion has settled">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="tau_scale" valueReference="95" causality="parameter" variability="tunable" initial="exact" description="Temporal scaling: tau = tau_scale times the demonstration's duration (docs/methods.md A.6)">
      <Real min="0.001" unit="1" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="model" valueReference="96" causality="parameter" variability="fixed" initial="exact" description="Learned bimanual skill model file; empty: resources/model.json of this FMU; a regular file of at most 64 MiB">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="dt_internal" valueReference="97" causality="parameter" variability="fixed" initial="exact" description="Internal integration step (RK4, docs/methods.md A.5); communication steps are divided into steps of at most this length; one fmi2DoStep takes at most 100000 internal steps (h up to 100000 dt_internal, 100 s at 1 ms), a longer step is refused">
      <Real min="1e-06" unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="nu_filter" valueReference="98" causality="parameter" variability="tunable" initial="exact" description="Time constant T of the speed input's filter (docs/methods.md D.1): T d(nu_ext)/dt = nu - nu_ext, solved exactly over each step; the streamed a and omegadot contain d(nu_ext)/dt (a jump of nu by dnu gives |d(nu_ext)/dt| at most |dnu|/T, no spike); nu_ext starts at nu at initialization; 0: nu held without filter and without its derivative">
      <Real min="0" max="100" unit="s" start="0.01"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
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
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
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
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
