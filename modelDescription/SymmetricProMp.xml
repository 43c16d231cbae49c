<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="SymmetricProMp"
  guid="{a8a4b518-943b-4519-b616-77d5ec887148}"
  description="Symmetric bimanual ProMP: arm 1 streams a ProMP (mean or a seeded sample) and arm 2 its reflection through a plane, sphere or vertical cylinder, with positions, velocities and accelerations (docs/methods.md H.1-H.3)"
  author="skillfmu"
  version="0.1.0"
  generationTool="skillfmu"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="SymmetricProMp"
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
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle calls (instantiate, set-up, initialization, terminate, reset), model loading, the sample drawn"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, e.g. an invalid surface or arm 1 outside the region where the surface's map is defined"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="5.0" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="surface.n[1]" valueReference="1" causality="input" variability="continuous" description="Plane normal x of n^T x + d = 0 (docs/methods.md H.2); used when surface_override is true and surface_kind = 1. Normalised by the FMU together with surface.d; zero length refused">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="surface.n[2]" valueReference="2" causality="input" variability="continuous" description="Plane normal y of n^T x + d = 0 (docs/methods.md H.2); used when surface_override is true and surface_kind = 1. Normalised by the FMU together with surface.d; zero length refused">
      <Real unit="1" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="surface.n[3]" valueReference="3" causality="input" variability="continuous" description="Plane normal z of n^T x + d = 0 (docs/methods.md H.2); used when surface_override is true and surface_kind = 1. Normalised by the FMU together with surface.d; zero length refused">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="surface.d" valueReference="4" causality="input" variability="continuous" description="Plane offset d of n^T x + d = 0 (docs/methods.md H.2); used when surface_override is true and surface_kind = 1">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="surface.c[1]" valueReference="5" causality="input" variability="continuous" description="Sphere centre x (surface_kind = 2); for the vertical cylinder (surface_kind = 3) c[1], c[2] are the axis and c[3] is unused (docs/methods.md H.2)">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="surface.c[2]" valueReference="6" causality="input" variability="continuous" description="Sphere centre y (surface_kind = 2); for the vertical cylinder (surface_kind = 3) c[1], c[2] are the axis and c[3] is unused (docs/methods.md H.2)">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="surface.c[3]" valueReference="7" causality="input" variability="continuous" description="Sphere centre z (surface_kind = 2); for the vertical cylinder (surface_kind = 3) c[1], c[2] are the axis and c[3] is unused (docs/methods.md H.2)">
      <Real min="-100.0" max="100.0" unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="surface.r" valueReference="8" causality="input" variability="continuous" description="Sphere / cylinder radius R &gt; 0 (docs/methods.md H.2); arm 1 must stay within radial distance (0, 2R) of the centre">
      <Real unit="m" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="surface_override" valueReference="9" causality="input" variability="discrete" description="true: the surface inputs (surface_kind, surface.*) replace the surface of the model file">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.p[1]" valueReference="10" causality="output" variability="continuous" initial="calculated" description="arm 1 (ProMP mean or sample, docs/methods.md H.1): end-effector position x">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.p[2]" valueReference="11" causality="output" variability="continuous" initial="calculated" description="arm 1 (ProMP mean or sample, docs/methods.md H.1): end-effector position y">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.p[3]" valueReference="12" causality="output" variability="continuous" initial="calculated" description="arm 1 (ProMP mean or sample, docs/methods.md H.1): end-effector position z">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.v[1]" valueReference="13" causality="output" variability="continuous" initial="calculated" description="arm 1 (ProMP mean or sample, docs/methods.md H.1): end-effector velocity x">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.v[2]" valueReference="14" causality="output" variability="continuous" initial="calculated" description="arm 1 (ProMP mean or sample, docs/methods.md H.1): end-effector velocity y">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.v[3]" valueReference="15" causality="output" variability="continuous" initial="calculated" description="arm 1 (ProMP mean or sample, docs/methods.md H.1): end-effector velocity z">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.a[1]" valueReference="16" causality="output" variability="continuous" initial="calculated" description="arm 1 (ProMP mean or sample, docs/methods.md H.1): end-effector acceleration x">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.a[2]" valueReference="17" causality="output" variability="continuous" initial="calculated" description="arm 1 (ProMP mean or sample, docs/methods.md H.1): end-effector acceleration y">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.a[3]" valueReference="18" causality="output" variability="continuous" initial="calculated" description="arm 1 (ProMP mean or sample, docs/methods.md H.1): end-effector acceleration z">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.p[1]" valueReference="19" causality="output" variability="continuous" initial="calculated" description="arm 2: the reflection of arm 1 through the surface (docs/methods.md H.2), in arm 2's base frame when the model has a base change: end-effector position x">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.p[2]" valueReference="20" causality="output" variability="continuous" initial="calculated" description="arm 2: the reflection of arm 1 through the surface (docs/methods.md H.2), in arm 2's base frame when the model has a base change: end-effector position y">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.p[3]" valueReference="21" causality="output" variability="continuous" initial="calculated" description="arm 2: the reflection of arm 1 through the surface (docs/methods.md H.2), in arm 2's base frame when the model has a base change: end-effector position z">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.v[1]" valueReference="22" causality="output" variability="continuous" initial="calculated" description="arm 2: the reflection of arm 1 through the surface (docs/methods.md H.2), in arm 2's base frame when the model has a base change: end-effector velocity x">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.v[2]" valueReference="23" causality="output" variability="continuous" initial="calculated" description="arm 2: the reflection of arm 1 through the surface (docs/methods.md H.2), in arm 2's base frame when the model has a base change: end-effector velocity y">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.v[3]" valueReference="24" causality="output" variability="continuous" initial="calculated" description="arm 2: the reflection of arm 1 through the surface (docs/methods.md H.2), in arm 2's base frame when the model has a base change: end-effector velocity z">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.a[1]" valueReference="25" causality="output" variability="continuous" initial="calculated" description="arm 2: the reflection of arm 1 through the surface (docs/methods.md H.2), in arm 2's base frame when the model has a base change: end-effector acceleration x">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.a[2]" valueReference="26" causality="output" variability="continuous" initial="calculated" description="arm 2: the reflection of arm 1 through the surface (docs/methods.md H.2), in arm 2's base frame when the model has a base change: end-effector acceleration y">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.a[3]" valueReference="27" causality="output" variability="continuous" initial="calculated" description="arm 2: the reflection of arm 1 through the surface (docs/methods.md H.2), in arm 2's base frame when the model has a base change: end-effector acceleration z">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="phase" valueReference="28" causality="output" variability="continuous" initial="calculated" description="Normalised time s in [0, 1] of the ProMP (docs/methods.md H.1), advanced by h / duration">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="done" valueReference="29" causality="output" variability="discrete" initial="calculated" description="true once phase has reached 1 (the trajectories then hold their final position)">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="surface_kind" valueReference="30" causality="parameter" variability="tunable" initial="exact" description="Surface used when surface_override is true: 1 plane, 2 sphere, 3 vertical cylinder (docs/methods.md H.2)">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="sample" valueReference="31" causality="parameter" variability="fixed" initial="exact" description="false: arm 1 streams the ProMP mean; true: a weight vector sampled at initialization from N(mu_w, Sigma_w) with seed (docs/methods.md H.1)">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="32" causality="parameter" variability="fixed" initial="exact" description="Seed of the sample drawn when sample is true (SplitMix64 + Box-Muller, reproducible on every platform)">
      <Integer min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="duration" valueReference="33" causality="parameter" variability="tunable" initial="exact" description="Duration of the movement (time scaling, docs/methods.md H.1: s = t / duration); 0: the demonstrations' mean duration from the model file">
      <Real min="0.0" unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="model" valueReference="34" causality="parameter" variability="fixed" initial="exact" description="Symmetric ProMP model file (skillfmu pack SymmetricProMp --model-out); empty: resources/model.json of this FMU; a regular file of at most 64 MiB">
      <String start=""/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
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
    </Outputs>
    <InitialUnknowns>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
