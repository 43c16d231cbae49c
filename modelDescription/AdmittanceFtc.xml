<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="AdmittanceFtc"
  guid="{0d343e5f-338c-457a-8780-18ec9cdc45c6}"
  description="Variable admittance + adaptive RBF-NN finite-time backstepping controller (seed 002, docs/methods.md F): the admittance turns the desired pose, learned stiffness and the wrench on the tool into a command pose, the limited differential IK into a joint command, and the funnel-constrained finite-time law with sigma-modified RBF adaptation into joint torques. A sampled controller: each fmi2DoStep(t, h) runs h / dt control periods with the inputs at t; the outputs are held until the next step."
  author="skillfmu"
  version="0.1.0"
  generationTool="skillfmu"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="AdmittanceFtc"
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
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/></Unit>
    <Unit name="rad/s2"><BaseUnit rad="1" s="-2"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle calls (instantiate, set-up, initialization, terminate, reset), robot model loading, controller rebuilds after a parameter change"/>
    <Category name="logStatusWarning" description="Warnings, once per episode: torque saturation, funnel approach (barrier band) and funnel violation, naming the joint and the values"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, e.g. rejected inputs (naming the variable and values) or a step size other than dt"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.001"/>
  <VendorAnnotations>
    <Tool name="skillfmu">
      <JointBuild joints="6">
        <Variable name="robot" start="ur5e" description="Nominal model M0, C0, G0 and kinematics of the controller: the name of a 6-joint robot description packed in resources/robots/ (ur5e)"/>
        <Variable name="q[1]" start="0.0"/>
        <Variable name="q[2]" start="-1.2"/>
        <Variable name="q[3]" start="1.5"/>
        <Variable name="q[4]" start="-1.9"/>
        <Variable name="q[5]" start="-1.57"/>
        <Variable name="q[6]" start="0.3"/>
        <Variable name="p_ref[1]" start="-0.6312507764099747" description="Desired tool position x, base frame (connects to CartesianDmp p[1]); default: the UR5e's tool position at the default q"/>
        <Variable name="p_ref[2]" start="-0.133379314140389" description="Desired tool position y, base frame (connects to CartesianDmp p[2]); default: the UR5e's tool position at the default q"/>
        <Variable name="p_ref[3]" start="0.34606727956052197" description="Desired tool position z, base frame (connects to CartesianDmp p[3]); default: the UR5e's tool position at the default q"/>
        <Variable name="quat_ref[1]" start="0.008345430586304714" description="Desired tool orientation quaternion (w), base frame (CartesianDmp quat[1]); must be unit within 1e-3 (renormalised); default: the UR5e's tool orientation at the default q"/>
        <Variable name="quat_ref[2]" start="-0.8047461374536594" description="Desired tool orientation quaternion (x), base frame (CartesianDmp quat[2]); must be unit within 1e-3 (renormalised); default: the UR5e's tool orientation at the default q"/>
        <Variable name="quat_ref[3]" start="-0.5934393796401485" description="Desired tool orientation quaternion (y), base frame (CartesianDmp quat[3]); must be unit within 1e-3 (renormalised); default: the UR5e's tool orientation at the default q"/>
        <Variable name="quat_ref[4]" start="0.011987941193583894" description="Desired tool orientation quaternion (z), base frame (CartesianDmp quat[4]); must be unit within 1e-3 (renormalised); default: the UR5e's tool orientation at the default q"/>
      </JointBuild>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="p_ref[1]" valueReference="1" causality="input" variability="continuous" description="Desired tool position x, base frame (connects to CartesianDmp p[1]); default: the WAM's tool position at the default q">
      <Real unit="m" min="-1000.0" max="1000.0" start="0.632745156899217"/>
    </ScalarVariable>
    <ScalarVariable name="p_ref[2]" valueReference="2" causality="input" variability="continuous" description="Desired tool position y, base frame (connects to CartesianDmp p[2]); default: the WAM's tool position at the default q">
      <Real unit="m" min="-1000.0" max="1000.0" start="0.07766298578683"/>
    </ScalarVariable>
    <ScalarVariable name="p_ref[3]" valueReference="3" causality="input" variability="continuous" description="Desired tool position z, base frame (connects to CartesianDmp p[3]); default: the WAM's tool position at the default q">
      <Real unit="m" min="-1000.0" max="1000.0" start="0.233906447239725"/>
    </ScalarVariable>
    <ScalarVariable name="v_ref[1]" valueReference="4" causality="input" variability="continuous" description="Desired tool velocity x, base frame (CartesianDmp v[1])">
      <Real unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="v_ref[2]" valueReference="5" causality="input" variability="continuous" description="Desired tool velocity y, base frame (CartesianDmp v[2])">
      <Real unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="v_ref[3]" valueReference="6" causality="input" variability="continuous" description="Desired tool velocity z, base frame (CartesianDmp v[3])">
      <Real unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="a_ref[1]" valueReference="7" causality="input" variability="continuous" description="Desired tool acceleration x (CartesianDmp a[1]); accepted for the interface, not used by the first-order admittance (docs/methods.md §F.1)">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="a_ref[2]" valueReference="8" causality="input" variability="continuous" description="Desired tool acceleration y (CartesianDmp a[2]); accepted for the interface, not used by the first-order admittance (docs/methods.md §F.1)">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="a_ref[3]" valueReference="9" causality="input" variability="continuous" description="Desired tool acceleration z (CartesianDmp a[3]); accepted for the interface, not used by the first-order admittance (docs/methods.md §F.1)">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="quat_ref[1]" valueReference="10" causality="input" variability="continuous" description="Desired tool orientation quaternion (w), base frame (CartesianDmp quat[1]); must be unit within 1e-3 (renormalised); default: the WAM's tool orientation at the default q">
      <Real unit="1" min="-1.001" max="1.001" start="0.0800524943447827"/>
    </ScalarVariable>
    <ScalarVariable name="quat_ref[2]" valueReference="11" causality="input" variability="continuous" description="Desired tool orientation quaternion (x), base frame (CartesianDmp quat[2]); must be unit within 1e-3 (renormalised); default: the WAM's tool orientation at the default q">
      <Real unit="1" min="-1.001" max="1.001" start="-0.18133296769385443"/>
    </ScalarVariable>
    <ScalarVariable name="quat_ref[3]" valueReference="12" causality="input" variability="continuous" description="Desired tool orientation quaternion (y), base frame (CartesianDmp quat[3]); must be unit within 1e-3 (renormalised); default: the WAM's tool orientation at the default q">
      <Real unit="1" min="-1.001" max="1.001" start="0.7625533940155496"/>
    </ScalarVariable>
    <ScalarVariable name="quat_ref[4]" valueReference="13" causality="input" variability="continuous" description="Desired tool orientation quaternion (z), base frame (CartesianDmp quat[4]); must be unit within 1e-3 (renormalised); default: the WAM's tool orientation at the default q">
      <Real unit="1" min="-1.001" max="1.001" start="0.6158102583197882"/>
    </ScalarVariable>
    <ScalarVariable name="omega_ref[1]" valueReference="14" causality="input" variability="continuous" description="Desired tool angular velocity x, base frame (CartesianDmp omega[1])">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_ref[2]" valueReference="15" causality="input" variability="continuous" description="Desired tool angular velocity y, base frame (CartesianDmp omega[2])">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_ref[3]" valueReference="16" causality="input" variability="continuous" description="Desired tool angular velocity z, base frame (CartesianDmp omega[3])">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omegadot_ref[1]" valueReference="17" causality="input" variability="continuous" description="Desired tool angular acceleration x (CartesianDmp omegadot[1]); accepted for the interface, not used by the first-order admittance">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omegadot_ref[2]" valueReference="18" causality="input" variability="continuous" description="Desired tool angular acceleration y (CartesianDmp omegadot[2]); accepted for the interface, not used by the first-order admittance">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omegadot_ref[3]" valueReference="19" causality="input" variability="continuous" description="Desired tool angular acceleration z (CartesianDmp omegadot[3]); accepted for the interface, not used by the first-order admittance">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="K_ref[1]" valueReference="20" causality="input" variability="continuous" description="Learned diagonal stiffness of the admittance, x (CartesianDmp K[1]; docs/methods.md §F.1 K_pd, K_od)">
      <Real unit="N/m" min="0.0" max="100000.0" start="500.0"/>
    </ScalarVariable>
    <ScalarVariable name="K_ref[2]" valueReference="21" causality="input" variability="continuous" description="Learned diagonal stiffness of the admittance, y (CartesianDmp K[2]; docs/methods.md §F.1 K_pd, K_od)">
      <Real unit="N/m" min="0.0" max="100000.0" start="500.0"/>
    </ScalarVariable>
    <ScalarVariable name="K_ref[3]" valueReference="22" causality="input" variability="continuous" description="Learned diagonal stiffness of the admittance, z (CartesianDmp K[3]; docs/methods.md §F.1 K_pd, K_od)">
      <Real unit="N/m" min="0.0" max="100000.0" start="500.0"/>
    </ScalarVariable>
    <ScalarVariable name="K_ref[4]" valueReference="23" causality="input" variability="continuous" description="Learned diagonal stiffness of the admittance, rx (CartesianDmp K[4]; docs/methods.md §F.1 K_pd, K_od)">
      <Real unit="N.m/rad" min="0.0" max="100000.0" start="50.0"/>
    </ScalarVariable>
    <ScalarVariable name="K_ref[5]" valueReference="24" causality="input" variability="continuous" description="Learned diagonal stiffness of the admittance, ry (CartesianDmp K[5]; docs/methods.md §F.1 K_pd, K_od)">
      <Real unit="N.m/rad" min="0.0" max="100000.0" start="50.0"/>
    </ScalarVariable>
    <ScalarVariable name="K_ref[6]" valueReference="25" causality="input" variability="continuous" description="Learned diagonal stiffness of the admittance, rz (CartesianDmp K[6]; docs/methods.md §F.1 K_pd, K_od)">
      <Real unit="N.m/rad" min="0.0" max="100000.0" start="50.0"/>
    </ScalarVariable>
    <ScalarVariable name="f_ext[1]" valueReference="26" causality="input" variability="continuous" description="Force applied TO the tool by the environment, x, base frame (§F sign convention: a push moves the command with the push)">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f_ext[2]" valueReference="27" causality="input" variability="continuous" description="Force applied TO the tool by the environment, y, base frame (§F sign convention: a push moves the command with the push)">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f_ext[3]" valueReference="28" causality="input" variability="continuous" description="Force applied TO the tool by the environment, z, base frame (§F sign convention: a push moves the command with the push)">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="m_ext[1]" valueReference="29" causality="input" variability="continuous" description="Moment applied TO the tool by the environment, x, base frame">
      <Real unit="N.m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="m_ext[2]" valueReference="30" causality="input" variability="continuous" description="Moment applied TO the tool by the environment, y, base frame">
      <Real unit="N.m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="m_ext[3]" valueReference="31" causality="input" variability="continuous" description="Moment applied TO the tool by the environment, z, base frame">
      <Real unit="N.m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q[1]" valueReference="32" causality="input" variability="continuous" description="Measured joint 1 position">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="33" causality="input" variability="continuous" description="Measured joint 2 position">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="34" causality="input" variability="continuous" description="Measured joint 3 position">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="q[4]" valueReference="35" causality="input" variability="continuous" description="Measured joint 4 position">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="1.6"/>
    </ScalarVariable>
    <ScalarVariable name="q[5]" valueReference="36" causality="input" variability="continuous" description="Measured joint 5 position">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-0.3"/>
    </ScalarVariable>
    <ScalarVariable name="q[6]" valueReference="37" causality="input" variability="continuous" description="Measured joint 6 position">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="q[7]" valueReference="38" causality="input" variability="continuous" description="Measured joint 7 position">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="qd[1]" valueReference="39" causality="input" variability="continuous" description="Measured joint 1 velocity">
      <Real unit="rad/s" min="-50.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd[2]" valueReference="40" causality="input" variability="continuous" description="Measured joint 2 velocity">
      <Real unit="rad/s" min="-50.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd[3]" valueReference="41" causality="input" variability="continuous" description="Measured joint 3 velocity">
      <Real unit="rad/s" min="-50.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd[4]" valueReference="42" causality="input" variability="continuous" description="Measured joint 4 velocity">
      <Real unit="rad/s" min="-50.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd[5]" valueReference="43" causality="input" variability="continuous" description="Measured joint 5 velocity">
      <Real unit="rad/s" min="-50.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd[6]" valueReference="44" causality="input" variability="continuous" description="Measured joint 6 velocity">
      <Real unit="rad/s" min="-50.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd[7]" valueReference="45" causality="input" variability="continuous" description="Measured joint 7 velocity">
      <Real unit="rad/s" min="-50.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau[1]" valueReference="46" causality="output" variability="continuous" initial="calculated" description="Commanded joint 1 torque, saturated to the torque limit; apply it over [t, t + h] (sampled: computed by fmi2DoStep(t, h) from the inputs at t and held over the step); before the first step: the nominal gravity torque G0(q) (hold torque)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[2]" valueReference="47" causality="output" variability="continuous" initial="calculated" description="Commanded joint 2 torque, saturated to the torque limit; apply it over [t, t + h] (sampled: computed by fmi2DoStep(t, h) from the inputs at t and held over the step); before the first step: the nominal gravity torque G0(q) (hold torque)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[3]" valueReference="48" causality="output" variability="continuous" initial="calculated" description="Commanded joint 3 torque, saturated to the torque limit; apply it over [t, t + h] (sampled: computed by fmi2DoStep(t, h) from the inputs at t and held over the step); before the first step: the nominal gravity torque G0(q) (hold torque)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[4]" valueReference="49" causality="output" variability="continuous" initial="calculated" description="Commanded joint 4 torque, saturated to the torque limit; apply it over [t, t + h] (sampled: computed by fmi2DoStep(t, h) from the inputs at t and held over the step); before the first step: the nominal gravity torque G0(q) (hold torque)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[5]" valueReference="50" causality="output" variability="continuous" initial="calculated" description="Commanded joint 5 torque, saturated to the torque limit; apply it over [t, t + h] (sampled: computed by fmi2DoStep(t, h) from the inputs at t and held over the step); before the first step: the nominal gravity torque G0(q) (hold torque)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[6]" valueReference="51" causality="output" variability="continuous" initial="calculated" description="Commanded joint 6 torque, saturated to the torque limit; apply it over [t, t + h] (sampled: computed by fmi2DoStep(t, h) from the inputs at t and held over the step); before the first step: the nominal gravity torque G0(q) (hold torque)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[7]" valueReference="52" causality="output" variability="continuous" initial="calculated" description="Commanded joint 7 torque, saturated to the torque limit; apply it over [t, t + h] (sampled: computed by fmi2DoStep(t, h) from the inputs at t and held over the step); before the first step: the nominal gravity torque G0(q) (hold torque)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_unsaturated[1]" valueReference="53" causality="output" variability="continuous" initial="calculated" description="Control law of joint 1 before saturation (docs/methods.md §F.7)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_unsaturated[2]" valueReference="54" causality="output" variability="continuous" initial="calculated" description="Control law of joint 2 before saturation (docs/methods.md §F.7)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_unsaturated[3]" valueReference="55" causality="output" variability="continuous" initial="calculated" description="Control law of joint 3 before saturation (docs/methods.md §F.7)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_unsaturated[4]" valueReference="56" causality="output" variability="continuous" initial="calculated" description="Control law of joint 4 before saturation (docs/methods.md §F.7)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_unsaturated[5]" valueReference="57" causality="output" variability="continuous" initial="calculated" description="Control law of joint 5 before saturation (docs/methods.md §F.7)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_unsaturated[6]" valueReference="58" causality="output" variability="continuous" initial="calculated" description="Control law of joint 6 before saturation (docs/methods.md §F.7)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_unsaturated[7]" valueReference="59" causality="output" variability="continuous" initial="calculated" description="Control law of joint 7 before saturation (docs/methods.md §F.7)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="p_cmd[1]" valueReference="60" causality="output" variability="continuous" initial="calculated" description="Command position y_r x of the admittance (docs/methods.md §F.1), base frame">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_cmd[2]" valueReference="61" causality="output" variability="continuous" initial="calculated" description="Command position y_r y of the admittance (docs/methods.md §F.1), base frame">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_cmd[3]" valueReference="62" causality="output" variability="continuous" initial="calculated" description="Command position y_r z of the admittance (docs/methods.md §F.1), base frame">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v_cmd[1]" valueReference="63" causality="output" variability="continuous" initial="calculated" description="Command velocity of the admittance x">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_cmd[2]" valueReference="64" causality="output" variability="continuous" initial="calculated" description="Command velocity of the admittance y">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_cmd[3]" valueReference="65" causality="output" variability="continuous" initial="calculated" description="Command velocity of the admittance z">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="quat_cmd[1]" valueReference="66" causality="output" variability="continuous" initial="calculated" description="Command orientation z_r of the admittance (w), base frame">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="quat_cmd[2]" valueReference="67" causality="output" variability="continuous" initial="calculated" description="Command orientation z_r of the admittance (x), base frame">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="quat_cmd[3]" valueReference="68" causality="output" variability="continuous" initial="calculated" description="Command orientation z_r of the admittance (y), base frame">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="quat_cmd[4]" valueReference="69" causality="output" variability="continuous" initial="calculated" description="Command orientation z_r of the admittance (z), base frame">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="omega_cmd[1]" valueReference="70" causality="output" variability="continuous" initial="calculated" description="Command angular velocity of the admittance x">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_cmd[2]" valueReference="71" causality="output" variability="continuous" initial="calculated" description="Command angular velocity of the admittance y">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_cmd[3]" valueReference="72" causality="output" variability="continuous" initial="calculated" description="Command angular velocity of the admittance z">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="q_cmd[1]" valueReference="73" causality="output" variability="continuous" initial="calculated" description="Joint command q_r of joint 1 (limited differential IK, docs/methods.md §F.2)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_cmd[2]" valueReference="74" causality="output" variability="continuous" initial="calculated" description="Joint command q_r of joint 2 (limited differential IK, docs/methods.md §F.2)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_cmd[3]" valueReference="75" causality="output" variability="continuous" initial="calculated" description="Joint command q_r of joint 3 (limited differential IK, docs/methods.md §F.2)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_cmd[4]" valueReference="76" causality="output" variability="continuous" initial="calculated" description="Joint command q_r of joint 4 (limited differential IK, docs/methods.md §F.2)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_cmd[5]" valueReference="77" causality="output" variability="continuous" initial="calculated" description="Joint command q_r of joint 5 (limited differential IK, docs/methods.md §F.2)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_cmd[6]" valueReference="78" causality="output" variability="continuous" initial="calculated" description="Joint command q_r of joint 6 (limited differential IK, docs/methods.md §F.2)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_cmd[7]" valueReference="79" causality="output" variability="continuous" initial="calculated" description="Joint command q_r of joint 7 (limited differential IK, docs/methods.md §F.2)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="qd_cmd[1]" valueReference="80" causality="output" variability="continuous" initial="calculated" description="Joint command velocity of joint 1">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_cmd[2]" valueReference="81" causality="output" variability="continuous" initial="calculated" description="Joint command velocity of joint 2">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_cmd[3]" valueReference="82" causality="output" variability="continuous" initial="calculated" description="Joint command velocity of joint 3">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_cmd[4]" valueReference="83" causality="output" variability="continuous" initial="calculated" description="Joint command velocity of joint 4">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_cmd[5]" valueReference="84" causality="output" variability="continuous" initial="calculated" description="Joint command velocity of joint 5">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_cmd[6]" valueReference="85" causality="output" variability="continuous" initial="calculated" description="Joint command velocity of joint 6">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_cmd[7]" valueReference="86" causality="output" variability="continuous" initial="calculated" description="Joint command velocity of joint 7">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_cmd[1]" valueReference="87" causality="output" variability="continuous" initial="calculated" description="Joint command acceleration of joint 1 (filtered difference)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_cmd[2]" valueReference="88" causality="output" variability="continuous" initial="calculated" description="Joint command acceleration of joint 2 (filtered difference)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_cmd[3]" valueReference="89" causality="output" variability="continuous" initial="calculated" description="Joint command acceleration of joint 3 (filtered difference)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_cmd[4]" valueReference="90" causality="output" variability="continuous" initial="calculated" description="Joint command acceleration of joint 4 (filtered difference)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_cmd[5]" valueReference="91" causality="output" variability="continuous" initial="calculated" description="Joint command acceleration of joint 5 (filtered difference)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_cmd[6]" valueReference="92" causality="output" variability="continuous" initial="calculated" description="Joint command acceleration of joint 6 (filtered difference)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_cmd[7]" valueReference="93" causality="output" variability="continuous" initial="calculated" description="Joint command acceleration of joint 7 (filtered difference)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="rho[1]" valueReference="94" causality="output" variability="continuous" initial="calculated" description="Funnel half-width rho of joint 1 = b k_a(t) (docs/methods.md §F.4)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rho[2]" valueReference="95" causality="output" variability="continuous" initial="calculated" description="Funnel half-width rho of joint 2 = b k_a(t) (docs/methods.md §F.4)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rho[3]" valueReference="96" causality="output" variability="continuous" initial="calculated" description="Funnel half-width rho of joint 3 = b k_a(t) (docs/methods.md §F.4)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rho[4]" valueReference="97" causality="output" variability="continuous" initial="calculated" description="Funnel half-width rho of joint 4 = b k_a(t) (docs/methods.md §F.4)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rho[5]" valueReference="98" causality="output" variability="continuous" initial="calculated" description="Funnel half-width rho of joint 5 = b k_a(t) (docs/methods.md §F.4)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rho[6]" valueReference="99" causality="output" variability="continuous" initial="calculated" description="Funnel half-width rho of joint 6 = b k_a(t) (docs/methods.md §F.4)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rho[7]" valueReference="100" causality="output" variability="continuous" initial="calculated" description="Funnel half-width rho of joint 7 = b k_a(t) (docs/methods.md §F.4)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="e1[1]" valueReference="101" causality="output" variability="continuous" initial="calculated" description="Tracking error e1 = q - q_r of joint 1 (docs/methods.md §F.4)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="e1[2]" valueReference="102" causality="output" variability="continuous" initial="calculated" description="Tracking error e1 = q - q_r of joint 2 (docs/methods.md §F.4)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="e1[3]" valueReference="103" causality="output" variability="continuous" initial="calculated" description="Tracking error e1 = q - q_r of joint 3 (docs/methods.md §F.4)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="e1[4]" valueReference="104" causality="output" variability="continuous" initial="calculated" description="Tracking error e1 = q - q_r of joint 4 (docs/methods.md §F.4)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="e1[5]" valueReference="105" causality="output" variability="continuous" initial="calculated" description="Tracking error e1 = q - q_r of joint 5 (docs/methods.md §F.4)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="e1[6]" valueReference="106" causality="output" variability="continuous" initial="calculated" description="Tracking error e1 = q - q_r of joint 6 (docs/methods.md §F.4)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="e1[7]" valueReference="107" causality="output" variability="continuous" initial="calculated" description="Tracking error e1 = q - q_r of joint 7 (docs/methods.md §F.4)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="s[1]" valueReference="108" causality="output" variability="continuous" initial="calculated" description="Sliding surface s = c e1 + e2 of joint 1 (docs/methods.md §F.6)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="s[2]" valueReference="109" causality="output" variability="continuous" initial="calculated" description="Sliding surface s = c e1 + e2 of joint 2 (docs/methods.md §F.6)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="s[3]" valueReference="110" causality="output" variability="continuous" initial="calculated" description="Sliding surface s = c e1 + e2 of joint 3 (docs/methods.md §F.6)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="s[4]" valueReference="111" causality="output" variability="continuous" initial="calculated" description="Sliding surface s = c e1 + e2 of joint 4 (docs/methods.md §F.6)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="s[5]" valueReference="112" causality="output" variability="continuous" initial="calculated" description="Sliding surface s = c e1 + e2 of joint 5 (docs/methods.md §F.6)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="s[6]" valueReference="113" causality="output" variability="continuous" initial="calculated" description="Sliding surface s = c e1 + e2 of joint 6 (docs/methods.md §F.6)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="s[7]" valueReference="114" causality="output" variability="continuous" initial="calculated" description="Sliding surface s = c e1 + e2 of joint 7 (docs/methods.md §F.6)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="W_norm[1]" valueReference="115" causality="output" variability="continuous" initial="calculated" description="Norm of the adaptive RBF weights of joint 1 (docs/methods.md §F.8)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="W_norm[2]" valueReference="116" causality="output" variability="continuous" initial="calculated" description="Norm of the adaptive RBF weights of joint 2 (docs/methods.md §F.8)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="W_norm[3]" valueReference="117" causality="output" variability="continuous" initial="calculated" description="Norm of the adaptive RBF weights of joint 3 (docs/methods.md §F.8)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="W_norm[4]" valueReference="118" causality="output" variability="continuous" initial="calculated" description="Norm of the adaptive RBF weights of joint 4 (docs/methods.md §F.8)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="W_norm[5]" valueReference="119" causality="output" variability="continuous" initial="calculated" description="Norm of the adaptive RBF weights of joint 5 (docs/methods.md §F.8)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="W_norm[6]" valueReference="120" causality="output" variability="continuous" initial="calculated" description="Norm of the adaptive RBF weights of joint 6 (docs/methods.md §F.8)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="W_norm[7]" valueReference="121" causality="output" variability="continuous" initial="calculated" description="Norm of the adaptive RBF weights of joint 7 (docs/methods.md §F.8)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="saturated[1]" valueReference="122" causality="output" variability="discrete" initial="calculated" description="true while the torque of joint 1 is saturated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="saturated[2]" valueReference="123" causality="output" variability="discrete" initial="calculated" description="true while the torque of joint 2 is saturated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="saturated[3]" valueReference="124" causality="output" variability="discrete" initial="calculated" description="true while the torque of joint 3 is saturated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="saturated[4]" valueReference="125" causality="output" variability="discrete" initial="calculated" description="true while the torque of joint 4 is saturated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="saturated[5]" valueReference="126" causality="output" variability="discrete" initial="calculated" description="true while the torque of joint 5 is saturated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="saturated[6]" valueReference="127" causality="output" variability="discrete" initial="calculated" description="true while the torque of joint 6 is saturated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="saturated[7]" valueReference="128" causality="output" variability="discrete" initial="calculated" description="true while the torque of joint 7 is saturated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="funnel_near[1]" valueReference="129" causality="output" variability="discrete" initial="calculated" description="true while |e1| of joint 1 is within the barrier band [(1 - barrier_eps) rho, rho): barrier terms evaluated at the clamp">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="funnel_near[2]" valueReference="130" causality="output" variability="discrete" initial="calculated" description="true while |e1| of joint 2 is within the barrier band [(1 - barrier_eps) rho, rho): barrier terms evaluated at the clamp">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="funnel_near[3]" valueReference="131" causality="output" variability="discrete" initial="calculated" description="true while |e1| of joint 3 is within the barrier band [(1 - barrier_eps) rho, rho): barrier terms evaluated at the clamp">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="funnel_near[4]" valueReference="132" causality="output" variability="discrete" initial="calculated" description="true while |e1| of joint 4 is within the barrier band [(1 - barrier_eps) rho, rho): barrier terms evaluated at the clamp">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="funnel_near[5]" valueReference="133" causality="output" variability="discrete" initial="calculated" description="true while |e1| of joint 5 is within the barrier band [(1 - barrier_eps) rho, rho): barrier terms evaluated at the clamp">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="funnel_near[6]" valueReference="134" causality="output" variability="discrete" initial="calculated" description="true while |e1| of joint 6 is within the barrier band [(1 - barrier_eps) rho, rho): barrier terms evaluated at the clamp">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="funnel_near[7]" valueReference="135" causality="output" variability="discrete" initial="calculated" description="true while |e1| of joint 7 is within the barrier band [(1 - barrier_eps) rho, rho): barrier terms evaluated at the clamp">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="funnel_violated[1]" valueReference="136" causality="output" variability="discrete" initial="calculated" description="true while |e1| &gt;= rho on joint 1: the funnel is violated, documented fallback law active">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="funnel_violated[2]" valueReference="137" causality="output" variability="discrete" initial="calculated" description="true while |e1| &gt;= rho on joint 2: the funnel is violated, documented fallback law active">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="funnel_violated[3]" valueReference="138" causality="output" variability="discrete" initial="calculated" description="true while |e1| &gt;= rho on joint 3: the funnel is violated, documented fallback law active">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="funnel_violated[4]" valueReference="139" causality="output" variability="discrete" initial="calculated" description="true while |e1| &gt;= rho on joint 4: the funnel is violated, documented fallback law active">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="funnel_violated[5]" valueReference="140" causality="output" variability="discrete" initial="calculated" description="true while |e1| &gt;= rho on joint 5: the funnel is violated, documented fallback law active">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="funnel_violated[6]" valueReference="141" causality="output" variability="discrete" initial="calculated" description="true while |e1| &gt;= rho on joint 6: the funnel is violated, documented fallback law active">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="funnel_violated[7]" valueReference="142" causality="output" variability="discrete" initial="calculated" description="true while |e1| &gt;= rho on joint 7: the funnel is violated, documented fallback law active">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="funnel_violations" valueReference="143" causality="output" variability="discrete" initial="calculated" description="Funnel-violation episodes so far (a joint leaving its funnel counts once per episode)">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="saturation_episodes" valueReference="144" causality="output" variability="discrete" initial="calculated" description="Torque-saturation episodes so far (a joint entering saturation counts once per episode)">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="k0" valueReference="145" causality="parameter" variability="tunable" initial="exact" description="Initial funnel width k0 of k_a(t) = (k0 - k_inf) exp(-a t) + k_inf, &gt; 0 (docs/methods.md §F.4, §F.9: 0.2)">
      <Real unit="rad" min="0.0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="k_inf" valueReference="146" causality="parameter" variability="tunable" initial="exact" description="Final funnel width k_inf, &gt; 0 (docs/methods.md §F.4, §F.9: 0.05; 0.01 = tightened funnel)">
      <Real unit="rad" min="0.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="a" valueReference="147" causality="parameter" variability="tunable" initial="exact" description="Funnel decay rate a (docs/methods.md §F.4, §F.9: 1)">
      <Real unit="1/s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu1[1]" valueReference="148" causality="parameter" variability="tunable" initial="exact" description="Asymmetric funnel mu_1,1: b = 1/mu1 for e1 &gt;= 0, joint 1, &gt; 0 (docs/methods.md §F.4, §F.9: 1)">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu1[2]" valueReference="149" causality="parameter" variability="tunable" initial="exact" description="Asymmetric funnel mu_2,1: b = 1/mu1 for e1 &gt;= 0, joint 2, &gt; 0 (docs/methods.md §F.4, §F.9: 1)">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu1[3]" valueReference="150" causality="parameter" variability="tunable" initial="exact" description="Asymmetric funnel mu_3,1: b = 1/mu1 for e1 &gt;= 0, joint 3, &gt; 0 (docs/methods.md §F.4, §F.9: 1)">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu1[4]" valueReference="151" causality="parameter" variability="tunable" initial="exact" description="Asymmetric funnel mu_4,1: b = 1/mu1 for e1 &gt;= 0, joint 4, &gt; 0 (docs/methods.md §F.4, §F.9: 1)">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu1[5]" valueReference="152" causality="parameter" variability="tunable" initial="exact" description="Asymmetric funnel mu_5,1: b = 1/mu1 for e1 &gt;= 0, joint 5, &gt; 0 (docs/methods.md §F.4, §F.9: 1)">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu1[6]" valueReference="153" causality="parameter" variability="tunable" initial="exact" description="Asymmetric funnel mu_6,1: b = 1/mu1 for e1 &gt;= 0, joint 6, &gt; 0 (docs/methods.md §F.4, §F.9: 1)">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu1[7]" valueReference="154" causality="parameter" variability="tunable" initial="exact" description="Asymmetric funnel mu_7,1: b = 1/mu1 for e1 &gt;= 0, joint 7, &gt; 0 (docs/methods.md §F.4, §F.9: 1)">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu2[1]" valueReference="155" causality="parameter" variability="tunable" initial="exact" description="Asymmetric funnel mu_1,2: b = 1/mu2 for e1 &lt; 0, joint 1, &gt; 0 (docs/methods.md §F.4, §F.9: 1)">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu2[2]" valueReference="156" causality="parameter" variability="tunable" initial="exact" description="Asymmetric funnel mu_2,2: b = 1/mu2 for e1 &lt; 0, joint 2, &gt; 0 (docs/methods.md §F.4, §F.9: 1)">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu2[3]" valueReference="157" causality="parameter" variability="tunable" initial="exact" description="Asymmetric funnel mu_3,2: b = 1/mu2 for e1 &lt; 0, joint 3, &gt; 0 (docs/methods.md §F.4, §F.9: 1)">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu2[4]" valueReference="158" causality="parameter" variability="tunable" initial="exact" description="Asymmetric funnel mu_4,2: b = 1/mu2 for e1 &lt; 0, joint 4, &gt; 0 (docs/methods.md §F.4, §F.9: 1)">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu2[5]" valueReference="159" causality="parameter" variability="tunable" initial="exact" description="Asymmetric funnel mu_5,2: b = 1/mu2 for e1 &lt; 0, joint 5, &gt; 0 (docs/methods.md §F.4, §F.9: 1)">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu2[6]" valueReference="160" causality="parameter" variability="tunable" initial="exact" description="Asymmetric funnel mu_6,2: b = 1/mu2 for e1 &lt; 0, joint 6, &gt; 0 (docs/methods.md §F.4, §F.9: 1)">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu2[7]" valueReference="161" causality="parameter" variability="tunable" initial="exact" description="Asymmetric funnel mu_7,2: b = 1/mu2 for e1 &lt; 0, joint 7, &gt; 0 (docs/methods.md §F.4, §F.9: 1)">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="k1[1]" valueReference="162" causality="parameter" variability="tunable" initial="exact" description="Virtual-control gain k1 of joint 1 (docs/methods.md §F.5, §F.9: 20)">
      <Real unit="1/s" min="0.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="k1[2]" valueReference="163" causality="parameter" variability="tunable" initial="exact" description="Virtual-control gain k1 of joint 2 (docs/methods.md §F.5, §F.9: 20)">
      <Real unit="1/s" min="0.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="k1[3]" valueReference="164" causality="parameter" variability="tunable" initial="exact" description="Virtual-control gain k1 of joint 3 (docs/methods.md §F.5, §F.9: 20)">
      <Real unit="1/s" min="0.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="k1[4]" valueReference="165" causality="parameter" variability="tunable" initial="exact" description="Virtual-control gain k1 of joint 4 (docs/methods.md §F.5, §F.9: 20)">
      <Real unit="1/s" min="0.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="k1[5]" valueReference="166" causality="parameter" variability="tunable" initial="exact" description="Virtual-control gain k1 of joint 5 (docs/methods.md §F.5, §F.9: 20)">
      <Real unit="1/s" min="0.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="k1[6]" valueReference="167" causality="parameter" variability="tunable" initial="exact" description="Virtual-control gain k1 of joint 6 (docs/methods.md §F.5, §F.9: 20)">
      <Real unit="1/s" min="0.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="k1[7]" valueReference="168" causality="parameter" variability="tunable" initial="exact" description="Virtual-control gain k1 of joint 7 (docs/methods.md §F.5, §F.9: 20)">
      <Real unit="1/s" min="0.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="k2[1]" valueReference="169" causality="parameter" variability="tunable" initial="exact" description="Sliding-surface gain k2 of joint 1 (docs/methods.md §F.7, §F.9: 10)">
      <Real unit="1/s" min="0.0" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="k2[2]" valueReference="170" causality="parameter" variability="tunable" initial="exact" description="Sliding-surface gain k2 of joint 2 (docs/methods.md §F.7, §F.9: 10)">
      <Real unit="1/s" min="0.0" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="k2[3]" valueReference="171" causality="parameter" variability="tunable" initial="exact" description="Sliding-surface gain k2 of joint 3 (docs/methods.md §F.7, §F.9: 10)">
      <Real unit="1/s" min="0.0" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="k2[4]" valueReference="172" causality="parameter" variability="tunable" initial="exact" description="Sliding-surface gain k2 of joint 4 (docs/methods.md §F.7, §F.9: 10)">
      <Real unit="1/s" min="0.0" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="k2[5]" valueReference="173" causality="parameter" variability="tunable" initial="exact" description="Sliding-surface gain k2 of joint 5 (docs/methods.md §F.7, §F.9: 10)">
      <Real unit="1/s" min="0.0" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="k2[6]" valueReference="174" causality="parameter" variability="tunable" initial="exact" description="Sliding-surface gain k2 of joint 6 (docs/methods.md §F.7, §F.9: 10)">
      <Real unit="1/s" min="0.0" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="k2[7]" valueReference="175" causality="parameter" variability="tunable" initial="exact" description="Sliding-surface gain k2 of joint 7 (docs/methods.md §F.7, §F.9: 10)">
      <Real unit="1/s" min="0.0" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="h1[1]" valueReference="176" causality="parameter" variability="tunable" initial="exact" description="Finite-time gain h1 of joint 1 on K_v1 (docs/methods.md §F.5, §F.9: 0.01; unit depends on gamma)">
      <Real unit="1" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="h1[2]" valueReference="177" causality="parameter" variability="tunable" initial="exact" description="Finite-time gain h1 of joint 2 on K_v1 (docs/methods.md §F.5, §F.9: 0.01; unit depends on gamma)">
      <Real unit="1" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="h1[3]" valueReference="178" causality="parameter" variability="tunable" initial="exact" description="Finite-time gain h1 of joint 3 on K_v1 (docs/methods.md §F.5, §F.9: 0.01; unit depends on gamma)">
      <Real unit="1" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="h1[4]" valueReference="179" causality="parameter" variability="tunable" initial="exact" description="Finite-time gain h1 of joint 4 on K_v1 (docs/methods.md §F.5, §F.9: 0.01; unit depends on gamma)">
      <Real unit="1" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="h1[5]" valueReference="180" causality="parameter" variability="tunable" initial="exact" description="Finite-time gain h1 of joint 5 on K_v1 (docs/methods.md §F.5, §F.9: 0.01; unit depends on gamma)">
      <Real unit="1" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="h1[6]" valueReference="181" causality="parameter" variability="tunable" initial="exact" description="Finite-time gain h1 of joint 6 on K_v1 (docs/methods.md §F.5, §F.9: 0.01; unit depends on gamma)">
      <Real unit="1" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="h1[7]" valueReference="182" causality="parameter" variability="tunable" initial="exact" description="Finite-time gain h1 of joint 7 on K_v1 (docs/methods.md §F.5, §F.9: 0.01; unit depends on gamma)">
      <Real unit="1" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="h2[1]" valueReference="183" causality="parameter" variability="tunable" initial="exact" description="Finite-time gain h2 of joint 1 on K_s (docs/methods.md §F.7, §F.9: 0.01; unit depends on gamma)">
      <Real unit="1" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="h2[2]" valueReference="184" causality="parameter" variability="tunable" initial="exact" description="Finite-time gain h2 of joint 2 on K_s (docs/methods.md §F.7, §F.9: 0.01; unit depends on gamma)">
      <Real unit="1" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="h2[3]" valueReference="185" causality="parameter" variability="tunable" initial="exact" description="Finite-time gain h2 of joint 3 on K_s (docs/methods.md §F.7, §F.9: 0.01; unit depends on gamma)">
      <Real unit="1" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="h2[4]" valueReference="186" causality="parameter" variability="tunable" initial="exact" description="Finite-time gain h2 of joint 4 on K_s (docs/methods.md §F.7, §F.9: 0.01; unit depends on gamma)">
      <Real unit="1" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="h2[5]" valueReference="187" causality="parameter" variability="tunable" initial="exact" description="Finite-time gain h2 of joint 5 on K_s (docs/methods.md §F.7, §F.9: 0.01; unit depends on gamma)">
      <Real unit="1" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="h2[6]" valueReference="188" causality="parameter" variability="tunable" initial="exact" description="Finite-time gain h2 of joint 6 on K_s (docs/methods.md §F.7, §F.9: 0.01; unit depends on gamma)">
      <Real unit="1" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="h2[7]" valueReference="189" causality="parameter" variability="tunable" initial="exact" description="Finite-time gain h2 of joint 7 on K_s (docs/methods.md §F.7, §F.9: 0.01; unit depends on gamma)">
      <Real unit="1" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="gamma" valueReference="190" causality="parameter" variability="tunable" initial="exact" description="Finite-time exponent gamma, in (0.5, 1) (docs/methods.md §F.4-F.6, §F.9: 0.6)">
      <Real unit="1" min="0.5" max="1.0" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="c" valueReference="191" causality="parameter" variability="tunable" initial="exact" description="Sliding-surface slope c of s = c e1 + e2, &gt; 0 (docs/methods.md §F.6, §F.9: 2)">
      <Real unit="1/s" min="0.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="beta[1]" valueReference="192" causality="parameter" variability="tunable" initial="exact" description="Robust term beta of joint 1 on sat(s/phi) (docs/methods.md §F.7; not given by the seed, controllers/src/admittance/ftc.rs: 0.5)">
      <Real unit="rad/s2" min="0.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="beta[2]" valueReference="193" causality="parameter" variability="tunable" initial="exact" description="Robust term beta of joint 2 on sat(s/phi) (docs/methods.md §F.7; not given by the seed, controllers/src/admittance/ftc.rs: 0.5)">
      <Real unit="rad/s2" min="0.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="beta[3]" valueReference="194" causality="parameter" variability="tunable" initial="exact" description="Robust term beta of joint 3 on sat(s/phi) (docs/methods.md §F.7; not given by the seed, controllers/src/admittance/ftc.rs: 0.5)">
      <Real unit="rad/s2" min="0.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="beta[4]" valueReference="195" causality="parameter" variability="tunable" initial="exact" description="Robust term beta of joint 4 on sat(s/phi) (docs/methods.md §F.7; not given by the seed, controllers/src/admittance/ftc.rs: 0.5)">
      <Real unit="rad/s2" min="0.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="beta[5]" valueReference="196" causality="parameter" variability="tunable" initial="exact" description="Robust term beta of joint 5 on sat(s/phi) (docs/methods.md §F.7; not given by the seed, controllers/src/admittance/ftc.rs: 0.5)">
      <Real unit="rad/s2" min="0.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="beta[6]" valueReference="197" causality="parameter" variability="tunable" initial="exact" description="Robust term beta of joint 6 on sat(s/phi) (docs/methods.md §F.7; not given by the seed, controllers/src/admittance/ftc.rs: 0.5)">
      <Real unit="rad/s2" min="0.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="beta[7]" valueReference="198" causality="parameter" variability="tunable" initial="exact" description="Robust term beta of joint 7 on sat(s/phi) (docs/methods.md §F.7; not given by the seed, controllers/src/admittance/ftc.rs: 0.5)">
      <Real unit="rad/s2" min="0.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="phi" valueReference="199" causality="parameter" variability="tunable" initial="exact" description="Boundary layer phi of sat(s/phi), &gt; 0 (docs/methods.md §F.7; not given by the seed: 0.05)">
      <Real unit="rad/s" min="0.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="Gamma_adapt[1]" valueReference="200" causality="parameter" variability="tunable" initial="exact" description="Adaptation gain Gamma_1 of dW_1/dt = -Gamma (theta s + sigma W); 0 disables adaptation (docs/methods.md §F.8 eq. 47; not given by the seed: 100)">
      <Real unit="1" min="0.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="Gamma_adapt[2]" valueReference="201" causality="parameter" variability="tunable" initial="exact" description="Adaptation gain Gamma_2 of dW_2/dt = -Gamma (theta s + sigma W); 0 disables adaptation (docs/methods.md §F.8 eq. 47; not given by the seed: 100)">
      <Real unit="1" min="0.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="Gamma_adapt[3]" valueReference="202" causality="parameter" variability="tunable" initial="exact" description="Adaptation gain Gamma_3 of dW_3/dt = -Gamma (theta s + sigma W); 0 disables adaptation (docs/methods.md §F.8 eq. 47; not given by the seed: 100)">
      <Real unit="1" min="0.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="Gamma_adapt[4]" valueReference="203" causality="parameter" variability="tunable" initial="exact" description="Adaptation gain Gamma_4 of dW_4/dt = -Gamma (theta s + sigma W); 0 disables adaptation (docs/methods.md §F.8 eq. 47; not given by the seed: 100)">
      <Real unit="1" min="0.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="Gamma_adapt[5]" valueReference="204" causality="parameter" variability="tunable" initial="exact" description="Adaptation gain Gamma_5 of dW_5/dt = -Gamma (theta s + sigma W); 0 disables adaptation (docs/methods.md §F.8 eq. 47; not given by the seed: 100)">
      <Real unit="1" min="0.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="Gamma_adapt[6]" valueReference="205" causality="parameter" variability="tunable" initial="exact" description="Adaptation gain Gamma_6 of dW_6/dt = -Gamma (theta s + sigma W); 0 disables adaptation (docs/methods.md §F.8 eq. 47; not given by the seed: 100)">
      <Real unit="1" min="0.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="Gamma_adapt[7]" valueReference="206" causality="parameter" variability="tunable" initial="exact" description="Adaptation gain Gamma_7 of dW_7/dt = -Gamma (theta s + sigma W); 0 disables adaptation (docs/methods.md §F.8 eq. 47; not given by the seed: 100)">
      <Real unit="1" min="0.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="sigma" valueReference="207" causality="parameter" variability="tunable" initial="exact" description="sigma-modification (leakage) of the adaptation (docs/methods.md §F.8; not given by the seed: 1e-4)">
      <Real unit="1" min="0.0" start="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="width_q" valueReference="208" causality="parameter" variability="tunable" initial="exact" description="RBF node width in q, &gt; 0 (docs/methods.md §F.8; not given by the seed: 0.05)">
      <Real unit="rad" min="0.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="width_qd" valueReference="209" causality="parameter" variability="tunable" initial="exact" description="RBF node width in qd, &gt; 0 (docs/methods.md §F.8; not given by the seed: 0.25)">
      <Real unit="rad/s" min="0.0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="rbf_spacing" valueReference="210" causality="parameter" variability="tunable" initial="exact" description="RBF node placement: a reference point farther than this many widths from every node becomes a node, &gt; 0 (docs/methods.md §F.8)">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_dot_tau" valueReference="211" causality="parameter" variability="tunable" initial="exact" description="Time constant of the filtered derivative of the virtual control alpha; 0 = unfiltered backward difference (docs/methods.md §F.5 [choice, verified]: 5 ms)">
      <Real unit="s" min="0.0" start="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="barrier_eps" valueReference="212" causality="parameter" variability="tunable" initial="exact" description="Barrier clamp: the barrier terms are evaluated at |e1| &lt;= (1 - barrier_eps) rho, in (0, 1) (controllers/src/admittance/funnel.rs)">
      <Real unit="1" min="0.0" max="1.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="zeta" valueReference="213" causality="parameter" variability="tunable" initial="exact" description="Admittance damping ratio: B = zeta sqrt(K) elementwise, &gt; 0 (docs/methods.md §F.1; not given by the seed: 1; unit sqrt(kg) resp. sqrt(kg m2))">
      <Real unit="1" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="clik_gain[1]" valueReference="214" causality="parameter" variability="tunable" initial="exact" description="Closed-loop IK gain of the joint command, linear (docs/methods.md §F.2)">
      <Real unit="1/s" min="0.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="clik_gain[2]" valueReference="215" causality="parameter" variability="tunable" initial="exact" description="Closed-loop IK gain of the joint command, angular (docs/methods.md §F.2)">
      <Real unit="1/s" min="0.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_filter_tau" valueReference="216" causality="parameter" variability="tunable" initial="exact" description="Time constant of the filtered joint-command acceleration qdd_cmd (docs/methods.md §F.2)">
      <Real unit="s" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[1]" valueReference="217" causality="parameter" variability="tunable" initial="exact" description="Torque limit of joint 1; 0 = the robot description's continuous torque limit (docs/methods.md §F.10)">
      <Real unit="N.m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[2]" valueReference="218" causality="parameter" variability="tunable" initial="exact" description="Torque limit of joint 2; 0 = the robot description's continuous torque limit (docs/methods.md §F.10)">
      <Real unit="N.m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[3]" valueReference="219" causality="parameter" variability="tunable" initial="exact" description="Torque limit of joint 3; 0 = the robot description's continuous torque limit (docs/methods.md §F.10)">
      <Real unit="N.m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[4]" valueReference="220" causality="parameter" variability="tunable" initial="exact" description="Torque limit of joint 4; 0 = the robot description's continuous torque limit (docs/methods.md §F.10)">
      <Real unit="N.m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[5]" valueReference="221" causality="parameter" variability="tunable" initial="exact" description="Torque limit of joint 5; 0 = the robot description's continuous torque limit (docs/methods.md §F.10)">
      <Real unit="N.m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[6]" valueReference="222" causality="parameter" variability="tunable" initial="exact" description="Torque limit of joint 6; 0 = the robot description's continuous torque limit (docs/methods.md §F.10)">
      <Real unit="N.m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[7]" valueReference="223" causality="parameter" variability="tunable" initial="exact" description="Torque limit of joint 7; 0 = the robot description's continuous torque limit (docs/methods.md §F.10)">
      <Real unit="N.m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="L" valueReference="224" causality="parameter" variability="fixed" initial="exact" description="Capacity L of the RBF network per joint (nodes placed online along the reference, docs/methods.md §F.8); fixed">
      <Integer min="1" max="4096" start="64"/>
    </ScalarVariable>
    <ScalarVariable name="dt" valueReference="225" causality="parameter" variability="fixed" initial="exact" description="Control period of this sampled controller: a communication step must be a whole multiple of it (n periods with the inputs held; at most 100000 per step), others are refused (docs/methods.md §F.8: integrated with the controller step)">
      <Real unit="s" min="1e-06" max="1.0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="q_rest[1]" valueReference="226" causality="parameter" variability="fixed" initial="exact" description="Rest posture of the IK's null-space task, joint 1; used when rest_from_q0 is false (docs/methods.md §F.2)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="q_rest[2]" valueReference="227" causality="parameter" variability="fixed" initial="exact" description="Rest posture of the IK's null-space task, joint 2; used when rest_from_q0 is false (docs/methods.md §F.2)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="q_rest[3]" valueReference="228" causality="parameter" variability="fixed" initial="exact" description="Rest posture of the IK's null-space task, joint 3; used when rest_from_q0 is false (docs/methods.md §F.2)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="q_rest[4]" valueReference="229" causality="parameter" variability="fixed" initial="exact" description="Rest posture of the IK's null-space task, joint 4; used when rest_from_q0 is false (docs/methods.md §F.2)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="1.6"/>
    </ScalarVariable>
    <ScalarVariable name="q_rest[5]" valueReference="230" causality="parameter" variability="fixed" initial="exact" description="Rest posture of the IK's null-space task, joint 5; used when rest_from_q0 is false (docs/methods.md §F.2)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-0.3"/>
    </ScalarVariable>
    <ScalarVariable name="q_rest[6]" valueReference="231" causality="parameter" variability="fixed" initial="exact" description="Rest posture of the IK's null-space task, joint 6; used when rest_from_q0 is false (docs/methods.md §F.2)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="q_rest[7]" valueReference="232" causality="parameter" variability="fixed" initial="exact" description="Rest posture of the IK's null-space task, joint 7; used when rest_from_q0 is false (docs/methods.md §F.2)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="rest_from_q0" valueReference="233" causality="parameter" variability="fixed" initial="exact" description="true: the IK's rest posture is the measured q at fmi2ExitInitializationMode (set q in initialization mode); false: q_rest">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="robot" valueReference="234" causality="parameter" variability="fixed" initial="exact" description="Nominal model M0, C0, G0 and kinematics of the controller: the name of a robot description packed in resources/robots/ (wam, lwr4)">
      <String start="wam"/>
    </ScalarVariable>
    <ScalarVariable name="base_rpy[1]" valueReference="235" causality="parameter" variability="fixed" initial="exact" description="Orientation of the arm's base in the world (roll, pitch, yaw; gravity is world -z): roll. Cartesian inputs and outputs stay in the base frame">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="base_rpy[2]" valueReference="236" causality="parameter" variability="fixed" initial="exact" description="Orientation of the arm's base in the world (roll, pitch, yaw; gravity is world -z): pitch. Cartesian inputs and outputs stay in the base frame">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="base_rpy[3]" valueReference="237" causality="parameter" variability="fixed" initial="exact" description="Orientation of the arm's base in the world (roll, pitch, yaw; gravity is world -z): yaw. Cartesian inputs and outputs stay in the base frame">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="wrench_filter_tau" valueReference="238" causality="parameter" variability="tunable" initial="exact" description="Time constant of the first-order low-pass applied to the measured wrench f_ext, m_ext before the admittance (docs/methods.md §F.1) and the wrench compensation (§F.7), like an F/T sensor's filter (§E.5 note); 0 = unfiltered. Without it, sensor noise passes straight into the commanded velocity">
      <Real unit="s" min="0.0" max="1.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="rbf_at_reference" valueReference="239" causality="parameter" variability="tunable" initial="exact" description="true: the RBF network is evaluated at the reference Z_r = [q_r; qd_r]; false: at the measured Z = [q; qd], which made a held pose a ~2 Hz limit cycle (docs/methods.md §F.8, network input)">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="aw_gain" valueReference="240" causality="parameter" variability="tunable" initial="exact" description="Gain kappa of the anti-windup funnel widening driven by the saturation excess M0^-1 (tau_unsaturated - tau); 0 = no widening (docs/methods.md §F.11)">
      <Real unit="1" min="0.0" max="100.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="aw_tau" valueReference="241" causality="parameter" variability="tunable" initial="exact" description="Decay time T_aw of the anti-windup funnel widening back to the nominal funnel once the torque is inside its limits, &gt; 0 (docs/methods.md §F.11)">
      <Real unit="s" min="0.0" max="10.0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="rho_widened[1]" valueReference="242" causality="output" variability="continuous" initial="calculated" description="Funnel half-width in force for joint 1: rho plus the anti-windup widening (docs/methods.md §F.11); equals rho while the torque never saturated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rho_widened[2]" valueReference="243" causality="output" variability="continuous" initial="calculated" description="Funnel half-width in force for joint 2: rho plus the anti-windup widening (docs/methods.md §F.11); equals rho while the torque never saturated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rho_widened[3]" valueReference="244" causality="output" variability="continuous" initial="calculated" description="Funnel half-width in force for joint 3: rho plus the anti-windup widening (docs/methods.md §F.11); equals rho while the torque never saturated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rho_widened[4]" valueReference="245" causality="output" variability="continuous" initial="calculated" description="Funnel half-width in force for joint 4: rho plus the anti-windup widening (docs/methods.md §F.11); equals rho while the torque never saturated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rho_widened[5]" valueReference="246" causality="output" variability="continuous" initial="calculated" description="Funnel half-width in force for joint 5: rho plus the anti-windup widening (docs/methods.md §F.11); equals rho while the torque never saturated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rho_widened[6]" valueReference="247" causality="output" variability="continuous" initial="calculated" description="Funnel half-width in force for joint 6: rho plus the anti-windup widening (docs/methods.md §F.11); equals rho while the torque never saturated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rho_widened[7]" valueReference="248" causality="output" variability="continuous" initial="calculated" description="Funnel half-width in force for joint 7: rho plus the anti-windup widening (docs/methods.md §F.11); equals rho while the torque never saturated">
      <Real unit="rad"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="121" dependencies=""/>
      <Unknown index="122" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="125" dependencies=""/>
      <Unknown index="126" dependencies=""/>
      <Unknown index="127" dependencies=""/>
      <Unknown index="128" dependencies=""/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="130" dependencies=""/>
      <Unknown index="131" dependencies=""/>
      <Unknown index="132" dependencies=""/>
      <Unknown index="133" dependencies=""/>
      <Unknown index="134" dependencies=""/>
      <Unknown index="135" dependencies=""/>
      <Unknown index="136" dependencies=""/>
      <Unknown index="137" dependencies=""/>
      <Unknown index="138" dependencies=""/>
      <Unknown index="139" dependencies=""/>
      <Unknown index="140" dependencies=""/>
      <Unknown index="141" dependencies=""/>
      <Unknown index="142" dependencies=""/>
      <Unknown index="143" dependencies=""/>
      <Unknown index="144" dependencies=""/>
      <Unknown index="242" dependencies=""/>
      <Unknown index="243" dependencies=""/>
      <Unknown index="244" dependencies=""/>
      <Unknown index="245" dependencies=""/>
      <Unknown index="246" dependencies=""/>
      <Unknown index="247" dependencies=""/>
      <Unknown index="248" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136"/>
      <Unknown index="137"/>
      <Unknown index="138"/>
      <Unknown index="139"/>
      <Unknown index="140"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
      <Unknown index="144"/>
      <Unknown index="242"/>
      <Unknown index="243"/>
      <Unknown index="244"/>
      <Unknown index="245"/>
      <Unknown index="246"/>
      <Unknown index="247"/>
      <Unknown index="248"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
