<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="JointQuintic"
  guid="{5b7e2c90-1d4a-4e63-8f2b-9a0c3d6e7f14}"
  description="Joint reference source: the minimum-jerk quintic from q_start to q_goal over [t_start, t_start + duration], constant before and after (docs/methods.md I.8). The outputs are the reference at the current communication point (a function of time: no dependency on inputs)."
  author="skillfmu"
  version="0.1.0"
  generationTool="skillfmu"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="JointQuintic"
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
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/></Unit>
    <Unit name="rad/s2"><BaseUnit rad="1" s="-2"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle calls (instantiate, set-up, initialization, terminate, reset)"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, e.g. a refused duration"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="6.0" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="q_start[1]" valueReference="0" causality="parameter" variability="fixed" initial="exact" description="Start position of joint 1, held until t_start (default: the WAM validation's pose A)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_start[2]" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Start position of joint 2, held until t_start (default: the WAM validation's pose A)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-0.6"/>
    </ScalarVariable>
    <ScalarVariable name="q_start[3]" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="Start position of joint 3, held until t_start (default: the WAM validation's pose A)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_start[4]" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="Start position of joint 4, held until t_start (default: the WAM validation's pose A)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="1.8"/>
    </ScalarVariable>
    <ScalarVariable name="q_start[5]" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="Start position of joint 5, held until t_start (default: the WAM validation's pose A)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_start[6]" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Start position of joint 6, held until t_start (default: the WAM validation's pose A)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="q_start[7]" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Start position of joint 7, held until t_start (default: the WAM validation's pose A)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_goal[1]" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Goal position of joint 1, reached at t_start + duration and held (default: the WAM validation's pose B)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.7"/>
    </ScalarVariable>
    <ScalarVariable name="q_goal[2]" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="Goal position of joint 2, reached at t_start + duration and held (default: the WAM validation's pose B)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="q_goal[3]" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="Goal position of joint 3, reached at t_start + duration and held (default: the WAM validation's pose B)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-0.6"/>
    </ScalarVariable>
    <ScalarVariable name="q_goal[4]" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="Goal position of joint 4, reached at t_start + duration and held (default: the WAM validation's pose B)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="q_goal[5]" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="Goal position of joint 5, reached at t_start + duration and held (default: the WAM validation's pose B)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-1.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_goal[6]" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="Goal position of joint 6, reached at t_start + duration and held (default: the WAM validation's pose B)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-0.5"/>
    </ScalarVariable>
    <ScalarVariable name="q_goal[7]" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="Goal position of joint 7, reached at t_start + duration and held (default: the WAM validation's pose B)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="t_start" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="Start time of the motion">
      <Real unit="s" min="-1000000000.0" max="1000000000.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="duration" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="Duration of the motion (&gt; 0)">
      <Real unit="s" min="1e-06" max="1000000000.0" start="3.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[1]" valueReference="16" causality="output" variability="continuous" initial="calculated" description="Reference position of joint 1 at the communication point (docs/methods.md §I.8; connects to PdBaseline q_ref[1])">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[2]" valueReference="17" causality="output" variability="continuous" initial="calculated" description="Reference position of joint 2 at the communication point (docs/methods.md §I.8; connects to PdBaseline q_ref[2])">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[3]" valueReference="18" causality="output" variability="continuous" initial="calculated" description="Reference position of joint 3 at the communication point (docs/methods.md §I.8; connects to PdBaseline q_ref[3])">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[4]" valueReference="19" causality="output" variability="continuous" initial="calculated" description="Reference position of joint 4 at the communication point (docs/methods.md §I.8; connects to PdBaseline q_ref[4])">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[5]" valueReference="20" causality="output" variability="continuous" initial="calculated" description="Reference position of joint 5 at the communication point (docs/methods.md §I.8; connects to PdBaseline q_ref[5])">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[6]" valueReference="21" causality="output" variability="continuous" initial="calculated" description="Reference position of joint 6 at the communication point (docs/methods.md §I.8; connects to PdBaseline q_ref[6])">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[7]" valueReference="22" causality="output" variability="continuous" initial="calculated" description="Reference position of joint 7 at the communication point (docs/methods.md §I.8; connects to PdBaseline q_ref[7])">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[1]" valueReference="23" causality="output" variability="continuous" initial="calculated" description="Reference velocity of joint 1 at the communication point (docs/methods.md §I.8; connects to PdBaseline qd_ref[1])">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[2]" valueReference="24" causality="output" variability="continuous" initial="calculated" description="Reference velocity of joint 2 at the communication point (docs/methods.md §I.8; connects to PdBaseline qd_ref[2])">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[3]" valueReference="25" causality="output" variability="continuous" initial="calculated" description="Reference velocity of joint 3 at the communication point (docs/methods.md §I.8; connects to PdBaseline qd_ref[3])">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[4]" valueReference="26" causality="output" variability="continuous" initial="calculated" description="Reference velocity of joint 4 at the communication point (docs/methods.md §I.8; connects to PdBaseline qd_ref[4])">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[5]" valueReference="27" causality="output" variability="continuous" initial="calculated" description="Reference velocity of joint 5 at the communication point (docs/methods.md §I.8; connects to PdBaseline qd_ref[5])">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[6]" valueReference="28" causality="output" variability="continuous" initial="calculated" description="Reference velocity of joint 6 at the communication point (docs/methods.md §I.8; connects to PdBaseline qd_ref[6])">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[7]" valueReference="29" causality="output" variability="continuous" initial="calculated" description="Reference velocity of joint 7 at the communication point (docs/methods.md §I.8; connects to PdBaseline qd_ref[7])">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_ref[1]" valueReference="30" causality="output" variability="continuous" initial="calculated" description="Reference acceleration of joint 1 at the communication point (docs/methods.md §I.8; connects to PdBaseline qdd_ref[1])">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_ref[2]" valueReference="31" causality="output" variability="continuous" initial="calculated" description="Reference acceleration of joint 2 at the communication point (docs/methods.md §I.8; connects to PdBaseline qdd_ref[2])">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_ref[3]" valueReference="32" causality="output" variability="continuous" initial="calculated" description="Reference acceleration of joint 3 at the communication point (docs/methods.md §I.8; connects to PdBaseline qdd_ref[3])">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_ref[4]" valueReference="33" causality="output" variability="continuous" initial="calculated" description="Reference acceleration of joint 4 at the communication point (docs/methods.md §I.8; connects to PdBaseline qdd_ref[4])">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_ref[5]" valueReference="34" causality="output" variability="continuous" initial="calculated" description="Reference acceleration of joint 5 at the communication point (docs/methods.md §I.8; connects to PdBaseline qdd_ref[5])">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_ref[6]" valueReference="35" causality="output" variability="continuous" initial="calculated" description="Reference acceleration of joint 6 at the communication point (docs/methods.md §I.8; connects to PdBaseline qdd_ref[6])">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_ref[7]" valueReference="36" causality="output" variability="continuous" initial="calculated" description="Reference acceleration of joint 7 at the communication point (docs/methods.md §I.8; connects to PdBaseline qdd_ref[7])">
      <Real unit="rad/s2"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
