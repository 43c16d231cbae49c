<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="PdBaseline"
  guid="{6f1f2d0e-5d3b-4c1e-9a57-0b7d4f1c2a01}"
  description="Joint-space PD controller with gravity compensation from the nominal robot model, feed-forward and torque saturation (seed 002 baseline): tau = sat(kp (q_ref - q) + kd (qd_ref - qd) + G0(q) + tau_ff, tau_max)"
  author="skillfmu"
  version="0.1.0"
  generationTool="skillfmu"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="PdBaseline"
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
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
    <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle calls (instantiate, set-up, initialization, terminate, reset)"/>
    <Category name="logStatusWarning" description="Warnings, e.g. the start of a torque-saturation episode"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.001"/>
  <VendorAnnotations>
    <Tool name="skillfmu">
      <JointBuild joints="6">
        <Variable name="robot" start="ur5e" description="Nominal model for gravity compensation G0(q): the name of a 6-joint robot description packed in resources/robots/ (ur5e), or none for a plain PD"/>
        <Variable name="kp[1]" start="3145.0" description="Proportional gain of joint 1 (default: the UR5e's, matched in bandwidth to the WAM's, robots/ur5e.json gains)"/>
        <Variable name="kp[2]" start="4315.0" description="Proportional gain of joint 2 (default: the UR5e's, matched in bandwidth to the WAM's, robots/ur5e.json gains)"/>
        <Variable name="kp[3]" start="2659.0" description="Proportional gain of joint 3 (default: the UR5e's, matched in bandwidth to the WAM's, robots/ur5e.json gains)"/>
        <Variable name="kp[4]" start="509.7" description="Proportional gain of joint 4 (default: the UR5e's, matched in bandwidth to the WAM's, robots/ur5e.json gains)"/>
        <Variable name="kp[5]" start="123.4" description="Proportional gain of joint 5 (default: the UR5e's, matched in bandwidth to the WAM's, robots/ur5e.json gains)"/>
        <Variable name="kp[6]" start="8.267" description="Proportional gain of joint 6 (default: the UR5e's, matched in bandwidth to the WAM's, robots/ur5e.json gains)"/>
        <Variable name="kd[1]" start="34.95" description="Derivative gain of joint 1 (default: the UR5e's, matched in bandwidth to the WAM's, robots/ur5e.json gains)"/>
        <Variable name="kd[2]" start="34.52" description="Derivative gain of joint 2 (default: the UR5e's, matched in bandwidth to the WAM's, robots/ur5e.json gains)"/>
        <Variable name="kd[3]" start="10.64" description="Derivative gain of joint 3 (default: the UR5e's, matched in bandwidth to the WAM's, robots/ur5e.json gains)"/>
        <Variable name="kd[4]" start="5.097" description="Derivative gain of joint 4 (default: the UR5e's, matched in bandwidth to the WAM's, robots/ur5e.json gains)"/>
        <Variable name="kd[5]" start="1.234" description="Derivative gain of joint 5 (default: the UR5e's, matched in bandwidth to the WAM's, robots/ur5e.json gains)"/>
        <Variable name="kd[6]" start="0.05167" description="Derivative gain of joint 6 (default: the UR5e's, matched in bandwidth to the WAM's, robots/ur5e.json gains)"/>
        <Variable name="tau_max[1]" start="150.0" description="Torque saturation of joint 1, &gt;= 0 (0 holds the joint torque-free) (default: the UR5e's torque limit, robots/ur5e.json)"/>
        <Variable name="tau_max[2]" start="150.0" description="Torque saturation of joint 2, &gt;= 0 (0 holds the joint torque-free) (default: the UR5e's torque limit, robots/ur5e.json)"/>
        <Variable name="tau_max[3]" start="150.0" description="Torque saturation of joint 3, &gt;= 0 (0 holds the joint torque-free) (default: the UR5e's torque limit, robots/ur5e.json)"/>
        <Variable name="tau_max[4]" start="28.0" description="Torque saturation of joint 4, &gt;= 0 (0 holds the joint torque-free) (default: the UR5e's torque limit, robots/ur5e.json)"/>
        <Variable name="tau_max[5]" start="28.0" description="Torque saturation of joint 5, &gt;= 0 (0 holds the joint torque-free) (default: the UR5e's torque limit, robots/ur5e.json)"/>
        <Variable name="tau_max[6]" start="28.0" description="Torque saturation of joint 6, &gt;= 0 (0 holds the joint torque-free) (default: the UR5e's torque limit, robots/ur5e.json)"/>
      </JointBuild>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="q[1]" valueReference="1" causality="input" variability="continuous" description="Measured joint 1 position">
      <Real min="-100.0" max="100.0" unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="2" causality="input" variability="continuous" description="Measured joint 2 position">
      <Real min="-100.0" max="100.0" unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="3" causality="input" variability="continuous" description="Measured joint 3 position">
      <Real min="-100.0" max="100.0" unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q[4]" valueReference="4" causality="input" variability="continuous" description="Measured joint 4 position">
      <Real min="-100.0" max="100.0" unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q[5]" valueReference="5" causality="input" variability="continuous" description="Measured joint 5 position">
      <Real min="-100.0" max="100.0" unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q[6]" valueReference="6" causality="input" variability="continuous" description="Measured joint 6 position">
      <Real min="-100.0" max="100.0" unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q[7]" valueReference="7" causality="input" variability="continuous" description="Measured joint 7 position">
      <Real min="-100.0" max="100.0" unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd[1]" valueReference="8" causality="input" variability="continuous" description="Measured joint 1 velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd[2]" valueReference="9" causality="input" variability="continuous" description="Measured joint 2 velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd[3]" valueReference="10" causality="input" variability="continuous" description="Measured joint 3 velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd[4]" valueReference="11" causality="input" variability="continuous" description="Measured joint 4 velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd[5]" valueReference="12" causality="input" variability="continuous" description="Measured joint 5 velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd[6]" valueReference="13" causality="input" variability="continuous" description="Measured joint 6 velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd[7]" valueReference="14" causality="input" variability="continuous" description="Measured joint 7 velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[1]" valueReference="15" causality="input" variability="continuous" description="Reference joint 1 position">
      <Real min="-100.0" max="100.0" unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[2]" valueReference="16" causality="input" variability="continuous" description="Reference joint 2 position">
      <Real min="-100.0" max="100.0" unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[3]" valueReference="17" causality="input" variability="continuous" description="Reference joint 3 position">
      <Real min="-100.0" max="100.0" unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[4]" valueReference="18" causality="input" variability="continuous" description="Reference joint 4 position">
      <Real min="-100.0" max="100.0" unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[5]" valueReference="19" causality="input" variability="continuous" description="Reference joint 5 position">
      <Real min="-100.0" max="100.0" unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[6]" valueReference="20" causality="input" variability="continuous" description="Reference joint 6 position">
      <Real min="-100.0" max="100.0" unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[7]" valueReference="21" causality="input" variability="continuous" description="Reference joint 7 position">
      <Real min="-100.0" max="100.0" unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[1]" valueReference="22" causality="input" variability="continuous" description="Reference joint 1 velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[2]" valueReference="23" causality="input" variability="continuous" description="Reference joint 2 velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[3]" valueReference="24" causality="input" variability="continuous" description="Reference joint 3 velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[4]" valueReference="25" causality="input" variability="continuous" description="Reference joint 4 velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[5]" valueReference="26" causality="input" variability="continuous" description="Reference joint 5 velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[6]" valueReference="27" causality="input" variability="continuous" description="Reference joint 6 velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[7]" valueReference="28" causality="input" variability="continuous" description="Reference joint 7 velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ff[1]" valueReference="29" causality="input" variability="continuous" description="Feed-forward torque of joint 1, added before saturation">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ff[2]" valueReference="30" causality="input" variability="continuous" description="Feed-forward torque of joint 2, added before saturation">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ff[3]" valueReference="31" causality="input" variability="continuous" description="Feed-forward torque of joint 3, added before saturation">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ff[4]" valueReference="32" causality="input" variability="continuous" description="Feed-forward torque of joint 4, added before saturation">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ff[5]" valueReference="33" causality="input" variability="continuous" description="Feed-forward torque of joint 5, added before saturation">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ff[6]" valueReference="34" causality="input" variability="continuous" description="Feed-forward torque of joint 6, added before saturation">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ff[7]" valueReference="35" causality="input" variability="continuous" description="Feed-forward torque of joint 7, added before saturation">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau[1]" valueReference="36" causality="output" variability="continuous" initial="calculated" description="Commanded joint 1 torque, saturated to +-tau_max[1]">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[2]" valueReference="37" causality="output" variability="continuous" initial="calculated" description="Commanded joint 2 torque, saturated to +-tau_max[2]">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[3]" valueReference="38" causality="output" variability="continuous" initial="calculated" description="Commanded joint 3 torque, saturated to +-tau_max[3]">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[4]" valueReference="39" causality="output" variability="continuous" initial="calculated" description="Commanded joint 4 torque, saturated to +-tau_max[4]">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[5]" valueReference="40" causality="output" variability="continuous" initial="calculated" description="Commanded joint 5 torque, saturated to +-tau_max[5]">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[6]" valueReference="41" causality="output" variability="continuous" initial="calculated" description="Commanded joint 6 torque, saturated to +-tau_max[6]">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[7]" valueReference="42" causality="output" variability="continuous" initial="calculated" description="Commanded joint 7 torque, saturated to +-tau_max[7]">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="kp[1]" valueReference="43" causality="parameter" variability="tunable" initial="exact" description="Proportional gain of joint 1 (default: libbarrett WAM default, robots.md)">
      <Real min="0" unit="N.m/rad" start="900"/>
    </ScalarVariable>
    <ScalarVariable name="kp[2]" valueReference="44" causality="parameter" variability="tunable" initial="exact" description="Proportional gain of joint 2 (default: libbarrett WAM default, robots.md)">
      <Real min="0" unit="N.m/rad" start="2500"/>
    </ScalarVariable>
    <ScalarVariable name="kp[3]" valueReference="45" causality="parameter" variability="tunable" initial="exact" description="Proportional gain of joint 3 (default: libbarrett WAM default, robots.md)">
      <Real min="0" unit="N.m/rad" start="600"/>
    </ScalarVariable>
    <ScalarVariable name="kp[4]" valueReference="46" causality="parameter" variability="tunable" initial="exact" description="Proportional gain of joint 4 (default: libbarrett WAM default, robots.md)">
      <Real min="0" unit="N.m/rad" start="500"/>
    </ScalarVariable>
    <ScalarVariable name="kp[5]" valueReference="47" causality="parameter" variability="tunable" initial="exact" description="Proportional gain of joint 5 (default: libbarrett WAM default, robots.md)">
      <Real min="0" unit="N.m/rad" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="kp[6]" valueReference="48" causality="parameter" variability="tunable" initial="exact" description="Proportional gain of joint 6 (default: libbarrett WAM default, robots.md)">
      <Real min="0" unit="N.m/rad" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="kp[7]" valueReference="49" causality="parameter" variability="tunable" initial="exact" description="Proportional gain of joint 7 (default: libbarrett WAM default, robots.md)">
      <Real min="0" unit="N.m/rad" start="8"/>
    </ScalarVariable>
    <ScalarVariable name="kd[1]" valueReference="50" causality="parameter" variability="tunable" initial="exact" description="Derivative gain of joint 1 (default: libbarrett WAM default, robots.md)">
      <Real min="0" unit="N.m.s/rad" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="kd[2]" valueReference="51" causality="parameter" variability="tunable" initial="exact" description="Derivative gain of joint 2 (default: libbarrett WAM default, robots.md)">
      <Real min="0" unit="N.m.s/rad" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="kd[3]" valueReference="52" causality="parameter" variability="tunable" initial="exact" description="Derivative gain of joint 3 (default: libbarrett WAM default, robots.md)">
      <Real min="0" unit="N.m.s/rad" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="kd[4]" valueReference="53" causality="parameter" variability="tunable" initial="exact" description="Derivative gain of joint 4 (default: libbarrett WAM default, robots.md)">
      <Real min="0" unit="N.m.s/rad" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="kd[5]" valueReference="54" causality="parameter" variability="tunable" initial="exact" description="Derivative gain of joint 5 (default: libbarrett WAM default, robots.md)">
      <Real min="0" unit="N.m.s/rad" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="kd[6]" valueReference="55" causality="parameter" variability="tunable" initial="exact" description="Derivative gain of joint 6 (default: libbarrett WAM default, robots.md)">
      <Real min="0" unit="N.m.s/rad" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="kd[7]" valueReference="56" causality="parameter" variability="tunable" initial="exact" description="Derivative gain of joint 7 (default: libbarrett WAM default, robots.md)">
      <Real min="0" unit="N.m.s/rad" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[1]" valueReference="57" causality="parameter" variability="tunable" initial="exact" description="Torque saturation of joint 1, >= 0 (0 holds the joint torque-free) (default: WAM continuous joint torque, robots.md)">
      <Real min="0" unit="N.m" start="62.6"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[2]" valueReference="58" causality="parameter" variability="tunable" initial="exact" description="Torque saturation of joint 2, >= 0 (0 holds the joint torque-free) (default: WAM continuous joint torque, robots.md)">
      <Real min="0" unit="N.m" start="42.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[3]" valueReference="59" causality="parameter" variability="tunable" initial="exact" description="Torque saturation of joint 3, >= 0 (0 holds the joint torque-free) (default: WAM continuous joint torque, robots.md)">
      <Real min="0" unit="N.m" start="42.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[4]" valueReference="60" causality="parameter" variability="tunable" initial="exact" description="Torque saturation of joint 4, >= 0 (0 holds the joint torque-free) (default: WAM continuous joint torque, robots.md)">
      <Real min="0" unit="N.m" start="26.8"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[5]" valueReference="61" causality="parameter" variability="tunable" initial="exact" description="Torque saturation of joint 5, >= 0 (0 holds the joint torque-free) (default: WAM continuous joint torque, robots.md)">
      <Real min="0" unit="N.m" start="3.4"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[6]" valueReference="62" causality="parameter" variability="tunable" initial="exact" description="Torque saturation of joint 6, >= 0 (0 holds the joint torque-free) (default: WAM continuous joint torque, robots.md)">
      <Real min="0" unit="N.m" start="3.4"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[7]" valueReference="63" causality="parameter" variability="tunable" initial="exact" description="Torque saturation of joint 7, >= 0 (0 holds the joint torque-free) (default: WAM continuous joint torque, robots.md)">
      <Real min="0" unit="N.m" start="1.36"/>
    </ScalarVariable>
    <ScalarVariable name="robot" valueReference="64" causality="parameter" variability="fixed" initial="exact" description="Nominal model for gravity compensation G0(q): the name of a robot description packed in resources/robots/ (wam, lwr4), or none for a plain PD">
      <String start="wam"/>
    </ScalarVariable>
    <ScalarVariable name="base_rpy[1]" valueReference="65" causality="parameter" variability="fixed" initial="exact" description="Orientation of the arm's base in the world (roll, pitch, yaw; gravity is world -z): roll">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="base_rpy[2]" valueReference="66" causality="parameter" variability="fixed" initial="exact" description="Orientation of the arm's base in the world (roll, pitch, yaw; gravity is world -z): pitch">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="base_rpy[3]" valueReference="67" causality="parameter" variability="fixed" initial="exact" description="Orientation of the arm's base in the world (roll, pitch, yaw; gravity is world -z): yaw">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 15 22 29"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 9 16 23 30"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 10 17 24 31"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 11 18 25 32"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 12 19 26 33"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 13 20 27 34"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 14 21 28 35"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 15 22 29 43 50 57 64 65 66 67"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 9 16 23 30 44 51 58 64 65 66 67"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 10 17 24 31 45 52 59 64 65 66 67"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 11 18 25 32 46 53 60 64 65 66 67"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 12 19 26 33 47 54 61 64 65 66 67"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 13 20 27 34 48 55 62 64 65 66 67"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 14 21 28 35 49 56 63 64 65 66 67"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
