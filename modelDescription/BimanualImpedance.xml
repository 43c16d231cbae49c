<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="BimanualImpedance"
  guid="{61f3a0d7-e949-5823-a830-c292ec025b8e}"
  description="Bimanual task-space impedance control in absolute/relative coordinates with compliance estimation and stiffness adaptation (seed 004; docs/methods.md E.2-E.6) for two 7-DOF arms of a rig"
  author="skillfmu"
  version="0.1.0"
  generationTool="skillfmu"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="BimanualImpedance"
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
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle calls (instantiate, set-up, initialization, terminate, reset), rig and profile loading, rebuilds after a parameter change"/>
    <Category name="logStatusWarning" description="Warnings, once per episode: torque saturation, relative rotation near 180 degrees, adapt_stiffness without a profile"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, e.g. rejected inputs (naming the variable and values)"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="5.0" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="arm1.q[1]" valueReference="1" causality="input" variability="continuous" description="Measured joint 1 position of arm1">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-1.627912"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q[2]" valueReference="2" causality="input" variability="continuous" description="Measured joint 2 position of arm1">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="1.579557"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q[3]" valueReference="3" causality="input" variability="continuous" description="Measured joint 3 position of arm1">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.087555"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q[4]" valueReference="4" causality="input" variability="continuous" description="Measured joint 4 position of arm1">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-1.169725"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q[5]" valueReference="5" causality="input" variability="continuous" description="Measured joint 5 position of arm1">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-0.225691"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q[6]" valueReference="6" causality="input" variability="continuous" description="Measured joint 6 position of arm1">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.401433"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q[7]" valueReference="7" causality="input" variability="continuous" description="Measured joint 7 position of arm1">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-1.03702"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd[1]" valueReference="8" causality="input" variability="continuous" description="Measured joint 1 velocity of arm1">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd[2]" valueReference="9" causality="input" variability="continuous" description="Measured joint 2 velocity of arm1">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd[3]" valueReference="10" causality="input" variability="continuous" description="Measured joint 3 velocity of arm1">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd[4]" valueReference="11" causality="input" variability="continuous" description="Measured joint 4 velocity of arm1">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd[5]" valueReference="12" causality="input" variability="continuous" description="Measured joint 5 velocity of arm1">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd[6]" valueReference="13" causality="input" variability="continuous" description="Measured joint 6 velocity of arm1">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd[7]" valueReference="14" causality="input" variability="continuous" description="Measured joint 7 velocity of arm1">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q[1]" valueReference="15" causality="input" variability="continuous" description="Measured joint 1 position of arm2">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-1.382684"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q[2]" valueReference="16" causality="input" variability="continuous" description="Measured joint 2 position of arm2">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="1.604651"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q[3]" valueReference="17" causality="input" variability="continuous" description="Measured joint 3 position of arm2">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-0.290527"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q[4]" valueReference="18" causality="input" variability="continuous" description="Measured joint 4 position of arm2">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-1.169725"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q[5]" valueReference="19" causality="input" variability="continuous" description="Measured joint 5 position of arm2">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.696005"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q[6]" valueReference="20" causality="input" variability="continuous" description="Measured joint 6 position of arm2">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.462878"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q[7]" valueReference="21" causality="input" variability="continuous" description="Measured joint 7 position of arm2">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.743711"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd[1]" valueReference="22" causality="input" variability="continuous" description="Measured joint 1 velocity of arm2">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd[2]" valueReference="23" causality="input" variability="continuous" description="Measured joint 2 velocity of arm2">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd[3]" valueReference="24" causality="input" variability="continuous" description="Measured joint 3 velocity of arm2">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd[4]" valueReference="25" causality="input" variability="continuous" description="Measured joint 4 velocity of arm2">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd[5]" valueReference="26" causality="input" variability="continuous" description="Measured joint 5 velocity of arm2">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd[6]" valueReference="27" causality="input" variability="continuous" description="Measured joint 6 velocity of arm2">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd[7]" valueReference="28" causality="input" variability="continuous" description="Measured joint 7 velocity of arm2">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.f_ext[1]" valueReference="29" causality="input" variability="continuous" description="Measured force applied TO arm1's tool by the environment, x, rig base frame, at the tool centre point (docs/methods.md E.3)">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.f_ext[2]" valueReference="30" causality="input" variability="continuous" description="Measured force applied TO arm1's tool by the environment, y, rig base frame, at the tool centre point (docs/methods.md E.3)">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.f_ext[3]" valueReference="31" causality="input" variability="continuous" description="Measured force applied TO arm1's tool by the environment, z, rig base frame, at the tool centre point (docs/methods.md E.3)">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.m_ext[1]" valueReference="32" causality="input" variability="continuous" description="Measured moment applied TO arm1's tool by the environment, x, rig base frame, about the tool centre point (docs/methods.md E.3)">
      <Real unit="N.m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.m_ext[2]" valueReference="33" causality="input" variability="continuous" description="Measured moment applied TO arm1's tool by the environment, y, rig base frame, about the tool centre point (docs/methods.md E.3)">
      <Real unit="N.m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.m_ext[3]" valueReference="34" causality="input" variability="continuous" description="Measured moment applied TO arm1's tool by the environment, z, rig base frame, about the tool centre point (docs/methods.md E.3)">
      <Real unit="N.m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.f_ext[1]" valueReference="35" causality="input" variability="continuous" description="Measured force applied TO arm2's tool by the environment, x, rig base frame, at the tool centre point (docs/methods.md E.3)">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.f_ext[2]" valueReference="36" causality="input" variability="continuous" description="Measured force applied TO arm2's tool by the environment, y, rig base frame, at the tool centre point (docs/methods.md E.3)">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.f_ext[3]" valueReference="37" causality="input" variability="continuous" description="Measured force applied TO arm2's tool by the environment, z, rig base frame, at the tool centre point (docs/methods.md E.3)">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.m_ext[1]" valueReference="38" causality="input" variability="continuous" description="Measured moment applied TO arm2's tool by the environment, x, rig base frame, about the tool centre point (docs/methods.md E.3)">
      <Real unit="N.m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.m_ext[2]" valueReference="39" causality="input" variability="continuous" description="Measured moment applied TO arm2's tool by the environment, y, rig base frame, about the tool centre point (docs/methods.md E.3)">
      <Real unit="N.m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.m_ext[3]" valueReference="40" causality="input" variability="continuous" description="Measured moment applied TO arm2's tool by the environment, z, rig base frame, about the tool centre point (docs/methods.md E.3)">
      <Real unit="N.m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.p_ref[1]" valueReference="41" causality="input" variability="continuous" description="Nominal absolute position x (docs/methods.md E.1; connects to BimanualDmp abs.p[1]); default: the rig at the default q">
      <Real unit="m" min="-1000.0" max="1000.0" start="0.5500001403505885"/>
    </ScalarVariable>
    <ScalarVariable name="abs.p_ref[2]" valueReference="42" causality="input" variability="continuous" description="Nominal absolute position y (docs/methods.md E.1; connects to BimanualDmp abs.p[2]); default: the rig at the default q">
      <Real unit="m" min="-1000.0" max="1000.0" start="3.453919695389773e-08"/>
    </ScalarVariable>
    <ScalarVariable name="abs.p_ref[3]" valueReference="43" causality="input" variability="continuous" description="Nominal absolute position z (docs/methods.md E.1; connects to BimanualDmp abs.p[3]); default: the rig at the default q">
      <Real unit="m" min="-1000.0" max="1000.0" start="0.999999960310816"/>
    </ScalarVariable>
    <ScalarVariable name="abs.quat_ref[1]" valueReference="44" causality="input" variability="continuous" description="Nominal absolute orientation quaternion w (BimanualDmp abs.quat[1])">
      <Real unit="1" min="-1.0" max="1.0" start="0.586100267530942"/>
    </ScalarVariable>
    <ScalarVariable name="abs.quat_ref[2]" valueReference="45" causality="input" variability="continuous" description="Nominal absolute orientation quaternion x (BimanualDmp abs.quat[2])">
      <Real unit="1" min="-1.0" max="1.0" start="0.5861002213206918"/>
    </ScalarVariable>
    <ScalarVariable name="abs.quat_ref[3]" valueReference="46" causality="input" variability="continuous" description="Nominal absolute orientation quaternion y (BimanualDmp abs.quat[3])">
      <Real unit="1" min="-1.0" max="1.0" start="0.395583845092789"/>
    </ScalarVariable>
    <ScalarVariable name="abs.quat_ref[4]" valueReference="47" causality="input" variability="continuous" description="Nominal absolute orientation quaternion z (BimanualDmp abs.quat[4])">
      <Real unit="1" min="-1.0" max="1.0" start="-0.3955836554631618"/>
    </ScalarVariable>
    <ScalarVariable name="abs.v_ref[1]" valueReference="48" causality="input" variability="continuous" description="Nominal absolute velocity x, rig base frame (BimanualDmp abs.v[1])">
      <Real unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.v_ref[2]" valueReference="49" causality="input" variability="continuous" description="Nominal absolute velocity y, rig base frame (BimanualDmp abs.v[2])">
      <Real unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.v_ref[3]" valueReference="50" causality="input" variability="continuous" description="Nominal absolute velocity z, rig base frame (BimanualDmp abs.v[3])">
      <Real unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.omega_ref[1]" valueReference="51" causality="input" variability="continuous" description="Nominal absolute angular velocity x, rig base frame (BimanualDmp abs.omega[1])">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.omega_ref[2]" valueReference="52" causality="input" variability="continuous" description="Nominal absolute angular velocity y, rig base frame (BimanualDmp abs.omega[2])">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.omega_ref[3]" valueReference="53" causality="input" variability="continuous" description="Nominal absolute angular velocity z, rig base frame (BimanualDmp abs.omega[3])">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.a_ref[1]" valueReference="54" causality="input" variability="continuous" description="Nominal absolute acceleration x, rig base frame (BimanualDmp abs.a[1])">
      <Real unit="m/s2" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.a_ref[2]" valueReference="55" causality="input" variability="continuous" description="Nominal absolute acceleration y, rig base frame (BimanualDmp abs.a[2])">
      <Real unit="m/s2" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.a_ref[3]" valueReference="56" causality="input" variability="continuous" description="Nominal absolute acceleration z, rig base frame (BimanualDmp abs.a[3])">
      <Real unit="m/s2" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.omegadot_ref[1]" valueReference="57" causality="input" variability="continuous" description="Nominal absolute angular acceleration x, rig base frame (BimanualDmp abs.omegadot[1])">
      <Real unit="rad/s2" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.omegadot_ref[2]" valueReference="58" causality="input" variability="continuous" description="Nominal absolute angular acceleration y, rig base frame (BimanualDmp abs.omegadot[2])">
      <Real unit="rad/s2" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.omegadot_ref[3]" valueReference="59" causality="input" variability="continuous" description="Nominal absolute angular acceleration z, rig base frame (BimanualDmp abs.omegadot[3])">
      <Real unit="rad/s2" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.p_ref[1]" valueReference="60" causality="input" variability="continuous" description="Nominal relative position x (docs/methods.md E.1; connects to BimanualDmp rel.p[1]); default: the rig at the default q">
      <Real unit="m" min="-1000.0" max="1000.0" start="-7.622256097833641e-08"/>
    </ScalarVariable>
    <ScalarVariable name="rel.p_ref[2]" valueReference="61" causality="input" variability="continuous" description="Nominal relative position y (docs/methods.md E.1; connects to BimanualDmp rel.p[2]); default: the rig at the default q">
      <Real unit="m" min="-1000.0" max="1000.0" start="-1.2887526170278463e-07"/>
    </ScalarVariable>
    <ScalarVariable name="rel.p_ref[3]" valueReference="62" causality="input" variability="continuous" description="Nominal relative position z (docs/methods.md E.1; connects to BimanualDmp rel.p[3]); default: the rig at the default q">
      <Real unit="m" min="-1000.0" max="1000.0" start="0.24000013470186657"/>
    </ScalarVariable>
    <ScalarVariable name="rel.quat_ref[1]" valueReference="63" causality="input" variability="continuous" description="Nominal relative orientation quaternion w (BimanualDmp rel.quat[1])">
      <Real unit="1" min="-1.0" max="1.0" start="0.9999999999998295"/>
    </ScalarVariable>
    <ScalarVariable name="rel.quat_ref[2]" valueReference="64" causality="input" variability="continuous" description="Nominal relative orientation quaternion x (BimanualDmp rel.quat[2])">
      <Real unit="1" min="-1.0" max="1.0" start="2.114661065144574e-07"/>
    </ScalarVariable>
    <ScalarVariable name="rel.quat_ref[3]" valueReference="65" causality="input" variability="continuous" description="Nominal relative orientation quaternion y (BimanualDmp rel.quat[3])">
      <Real unit="1" min="-1.0" max="1.0" start="-5.43030135358169e-07"/>
    </ScalarVariable>
    <ScalarVariable name="rel.quat_ref[4]" valueReference="66" causality="input" variability="continuous" description="Nominal relative orientation quaternion z (BimanualDmp rel.quat[4])">
      <Real unit="1" min="-1.0" max="1.0" start="1.4044768320564671e-08"/>
    </ScalarVariable>
    <ScalarVariable name="rel.v_ref[1]" valueReference="67" causality="input" variability="continuous" description="Nominal relative velocity x, absolute frame (docs/methods.md E.2) (BimanualDmp rel.v[1])">
      <Real unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.v_ref[2]" valueReference="68" causality="input" variability="continuous" description="Nominal relative velocity y, absolute frame (docs/methods.md E.2) (BimanualDmp rel.v[2])">
      <Real unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.v_ref[3]" valueReference="69" causality="input" variability="continuous" description="Nominal relative velocity z, absolute frame (docs/methods.md E.2) (BimanualDmp rel.v[3])">
      <Real unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.omega_ref[1]" valueReference="70" causality="input" variability="continuous" description="Nominal relative angular velocity x, absolute frame (docs/methods.md E.2) (BimanualDmp rel.omega[1])">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.omega_ref[2]" valueReference="71" causality="input" variability="continuous" description="Nominal relative angular velocity y, absolute frame (docs/methods.md E.2) (BimanualDmp rel.omega[2])">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.omega_ref[3]" valueReference="72" causality="input" variability="continuous" description="Nominal relative angular velocity z, absolute frame (docs/methods.md E.2) (BimanualDmp rel.omega[3])">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.a_ref[1]" valueReference="73" causality="input" variability="continuous" description="Nominal relative acceleration x, absolute frame (docs/methods.md E.2) (BimanualDmp rel.a[1])">
      <Real unit="m/s2" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.a_ref[2]" valueReference="74" causality="input" variability="continuous" description="Nominal relative acceleration y, absolute frame (docs/methods.md E.2) (BimanualDmp rel.a[2])">
      <Real unit="m/s2" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.a_ref[3]" valueReference="75" causality="input" variability="continuous" description="Nominal relative acceleration z, absolute frame (docs/methods.md E.2) (BimanualDmp rel.a[3])">
      <Real unit="m/s2" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.omegadot_ref[1]" valueReference="76" causality="input" variability="continuous" description="Nominal relative angular acceleration x, absolute frame (docs/methods.md E.2) (BimanualDmp rel.omegadot[1])">
      <Real unit="rad/s2" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.omegadot_ref[2]" valueReference="77" causality="input" variability="continuous" description="Nominal relative angular acceleration y, absolute frame (docs/methods.md E.2) (BimanualDmp rel.omegadot[2])">
      <Real unit="rad/s2" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.omegadot_ref[3]" valueReference="78" causality="input" variability="continuous" description="Nominal relative angular acceleration z, absolute frame (docs/methods.md E.2) (BimanualDmp rel.omegadot[3])">
      <Real unit="rad/s2" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.f_ref[1]" valueReference="79" causality="input" variability="continuous" description="Desired absolute force x F_e,d (docs/methods.md E.3, E.6; the force feedback K_f (F_e,d - F_e))">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.f_ref[2]" valueReference="80" causality="input" variability="continuous" description="Desired absolute force y F_e,d (docs/methods.md E.3, E.6; the force feedback K_f (F_e,d - F_e))">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.f_ref[3]" valueReference="81" causality="input" variability="continuous" description="Desired absolute force z F_e,d (docs/methods.md E.3, E.6; the force feedback K_f (F_e,d - F_e))">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.m_ref[1]" valueReference="82" causality="input" variability="continuous" description="Desired absolute moment x (docs/methods.md E.3, E.6)">
      <Real unit="N.m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.m_ref[2]" valueReference="83" causality="input" variability="continuous" description="Desired absolute moment y (docs/methods.md E.3, E.6)">
      <Real unit="N.m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="abs.m_ref[3]" valueReference="84" causality="input" variability="continuous" description="Desired absolute moment z (docs/methods.md E.3, E.6)">
      <Real unit="N.m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.f_ref[1]" valueReference="85" causality="input" variability="continuous" description="Desired relative force x F_e,d (docs/methods.md E.3, E.6; the force feedback K_f (F_e,d - F_e))">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.f_ref[2]" valueReference="86" causality="input" variability="continuous" description="Desired relative force y F_e,d (docs/methods.md E.3, E.6; the force feedback K_f (F_e,d - F_e))">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.f_ref[3]" valueReference="87" causality="input" variability="continuous" description="Desired relative force z F_e,d (docs/methods.md E.3, E.6; the force feedback K_f (F_e,d - F_e))">
      <Real unit="N" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.m_ref[1]" valueReference="88" causality="input" variability="continuous" description="Desired relative moment x (docs/methods.md E.3, E.6)">
      <Real unit="N.m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.m_ref[2]" valueReference="89" causality="input" variability="continuous" description="Desired relative moment y (docs/methods.md E.3, E.6)">
      <Real unit="N.m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rel.m_ref[3]" valueReference="90" causality="input" variability="continuous" description="Desired relative moment z (docs/methods.md E.3, E.6)">
      <Real unit="N.m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="W_a[1]" valueReference="91" causality="input" variability="continuous" description="Weight of the absolute task row x (docs/methods.md E.6: J_e = [W_a J_a; J_r]); 0 frees the absolute coordinates, 1 controls them">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="W_a[2]" valueReference="92" causality="input" variability="continuous" description="Weight of the absolute task row y (docs/methods.md E.6: J_e = [W_a J_a; J_r]); 0 frees the absolute coordinates, 1 controls them">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="W_a[3]" valueReference="93" causality="input" variability="continuous" description="Weight of the absolute task row z (docs/methods.md E.6: J_e = [W_a J_a; J_r]); 0 frees the absolute coordinates, 1 controls them">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="W_a[4]" valueReference="94" causality="input" variability="continuous" description="Weight of the absolute task row rx (docs/methods.md E.6: J_e = [W_a J_a; J_r]); 0 frees the absolute coordinates, 1 controls them">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="W_a[5]" valueReference="95" causality="input" variability="continuous" description="Weight of the absolute task row ry (docs/methods.md E.6: J_e = [W_a J_a; J_r]); 0 frees the absolute coordinates, 1 controls them">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="W_a[6]" valueReference="96" causality="input" variability="continuous" description="Weight of the absolute task row rz (docs/methods.md E.6: J_e = [W_a J_a; J_r]); 0 frees the absolute coordinates, 1 controls them">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="phase" valueReference="97" causality="input" variability="continuous" description="Phase x of the nominal trajectory (connects to BimanualDmp phase); selects the encoded Sigma(x) of the stiffness profile (docs/methods.md E.4-E.5)">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="adapt_stiffness" valueReference="98" causality="input" variability="discrete" description="true: stiffness in use K(x) = clip(kappa - Sigma(x), K_min, kappa) from the encoded profile (docs/methods.md E.5; needs sigma_profile); false: K = kappa">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="estimate_stiffness" valueReference="99" causality="input" variability="discrete" description="true: run the effective-stiffness estimator (docs/methods.md E.4) and output its Sigma; false: the estimator holds">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.tau[1]" valueReference="100" causality="output" variability="continuous" initial="calculated" description="Commanded joint 1 torque of arm1 (docs/methods.md E.6), saturated to the torque limit; computed by fmi2DoStep(t, h) from the inputs at t and held over the step; before the first step: the nominal h_e (gravity) torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.tau[2]" valueReference="101" causality="output" variability="continuous" initial="calculated" description="Commanded joint 2 torque of arm1 (docs/methods.md E.6), saturated to the torque limit; computed by fmi2DoStep(t, h) from the inputs at t and held over the step; before the first step: the nominal h_e (gravity) torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.tau[3]" valueReference="102" causality="output" variability="continuous" initial="calculated" description="Commanded joint 3 torque of arm1 (docs/methods.md E.6), saturated to the torque limit; computed by fmi2DoStep(t, h) from the inputs at t and held over the step; before the first step: the nominal h_e (gravity) torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.tau[4]" valueReference="103" causality="output" variability="continuous" initial="calculated" description="Commanded joint 4 torque of arm1 (docs/methods.md E.6), saturated to the torque limit; computed by fmi2DoStep(t, h) from the inputs at t and held over the step; before the first step: the nominal h_e (gravity) torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.tau[5]" valueReference="104" causality="output" variability="continuous" initial="calculated" description="Commanded joint 5 torque of arm1 (docs/methods.md E.6), saturated to the torque limit; computed by fmi2DoStep(t, h) from the inputs at t and held over the step; before the first step: the nominal h_e (gravity) torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.tau[6]" valueReference="105" causality="output" variability="continuous" initial="calculated" description="Commanded joint 6 torque of arm1 (docs/methods.md E.6), saturated to the torque limit; computed by fmi2DoStep(t, h) from the inputs at t and held over the step; before the first step: the nominal h_e (gravity) torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.tau[7]" valueReference="106" causality="output" variability="continuous" initial="calculated" description="Commanded joint 7 torque of arm1 (docs/methods.md E.6), saturated to the torque limit; computed by fmi2DoStep(t, h) from the inputs at t and held over the step; before the first step: the nominal h_e (gravity) torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.tau[1]" valueReference="107" causality="output" variability="continuous" initial="calculated" description="Commanded joint 1 torque of arm2 (docs/methods.md E.6), saturated to the torque limit; computed by fmi2DoStep(t, h) from the inputs at t and held over the step; before the first step: the nominal h_e (gravity) torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.tau[2]" valueReference="108" causality="output" variability="continuous" initial="calculated" description="Commanded joint 2 torque of arm2 (docs/methods.md E.6), saturated to the torque limit; computed by fmi2DoStep(t, h) from the inputs at t and held over the step; before the first step: the nominal h_e (gravity) torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.tau[3]" valueReference="109" causality="output" variability="continuous" initial="calculated" description="Commanded joint 3 torque of arm2 (docs/methods.md E.6), saturated to the torque limit; computed by fmi2DoStep(t, h) from the inputs at t and held over the step; before the first step: the nominal h_e (gravity) torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.tau[4]" valueReference="110" causality="output" variability="continuous" initial="calculated" description="Commanded joint 4 torque of arm2 (docs/methods.md E.6), saturated to the torque limit; computed by fmi2DoStep(t, h) from the inputs at t and held over the step; before the first step: the nominal h_e (gravity) torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.tau[5]" valueReference="111" causality="output" variability="continuous" initial="calculated" description="Commanded joint 5 torque of arm2 (docs/methods.md E.6), saturated to the torque limit; computed by fmi2DoStep(t, h) from the inputs at t and held over the step; before the first step: the nominal h_e (gravity) torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.tau[6]" valueReference="112" causality="output" variability="continuous" initial="calculated" description="Commanded joint 6 torque of arm2 (docs/methods.md E.6), saturated to the torque limit; computed by fmi2DoStep(t, h) from the inputs at t and held over the step; before the first step: the nominal h_e (gravity) torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.tau[7]" valueReference="113" causality="output" variability="continuous" initial="calculated" description="Commanded joint 7 torque of arm2 (docs/methods.md E.6), saturated to the torque limit; computed by fmi2DoStep(t, h) from the inputs at t and held over the step; before the first step: the nominal h_e (gravity) torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="abs.K[1]" valueReference="114" causality="output" variability="continuous" initial="calculated" description="Stiffness in use, abs axis 1 (docs/methods.md E.5)">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="abs.K[2]" valueReference="115" causality="output" variability="continuous" initial="calculated" description="Stiffness in use, abs axis 2 (docs/methods.md E.5)">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="abs.K[3]" valueReference="116" causality="output" variability="continuous" initial="calculated" description="Stiffness in use, abs axis 3 (docs/methods.md E.5)">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="abs.K[4]" valueReference="117" causality="output" variability="continuous" initial="calculated" description="Stiffness in use, abs axis 4 (docs/methods.md E.5)">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="abs.K[5]" valueReference="118" causality="output" variability="continuous" initial="calculated" description="Stiffness in use, abs axis 5 (docs/methods.md E.5)">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="abs.K[6]" valueReference="119" causality="output" variability="continuous" initial="calculated" description="Stiffness in use, abs axis 6 (docs/methods.md E.5)">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="rel.K[1]" valueReference="120" causality="output" variability="continuous" initial="calculated" description="Stiffness in use, rel axis 1 (docs/methods.md E.5)">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="rel.K[2]" valueReference="121" causality="output" variability="continuous" initial="calculated" description="Stiffness in use, rel axis 2 (docs/methods.md E.5)">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="rel.K[3]" valueReference="122" causality="output" variability="continuous" initial="calculated" description="Stiffness in use, rel axis 3 (docs/methods.md E.5)">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="rel.K[4]" valueReference="123" causality="output" variability="continuous" initial="calculated" description="Stiffness in use, rel axis 4 (docs/methods.md E.5)">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="rel.K[5]" valueReference="124" causality="output" variability="continuous" initial="calculated" description="Stiffness in use, rel axis 5 (docs/methods.md E.5)">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="rel.K[6]" valueReference="125" causality="output" variability="continuous" initial="calculated" description="Stiffness in use, rel axis 6 (docs/methods.md E.5)">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="abs.Sigma[1]" valueReference="126" causality="output" variability="continuous" initial="calculated" description="Estimated effective environment stiffness, abs axis 1 (docs/methods.md E.4; recursive least squares with forgetting, contact latching, clipped &gt;= 0)">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="abs.Sigma[2]" valueReference="127" causality="output" variability="continuous" initial="calculated" description="Estimated effective environment stiffness, abs axis 2 (docs/methods.md E.4; recursive least squares with forgetting, contact latching, clipped &gt;= 0)">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="abs.Sigma[3]" valueReference="128" causality="output" variability="continuous" initial="calculated" description="Estimated effective environment stiffness, abs axis 3 (docs/methods.md E.4; recursive least squares with forgetting, contact latching, clipped &gt;= 0)">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="abs.Sigma[4]" valueReference="129" causality="output" variability="continuous" initial="calculated" description="Estimated effective environment stiffness, abs axis 4 (docs/methods.md E.4; recursive least squares with forgetting, contact latching, clipped &gt;= 0)">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="abs.Sigma[5]" valueReference="130" causality="output" variability="continuous" initial="calculated" description="Estimated effective environment stiffness, abs axis 5 (docs/methods.md E.4; recursive least squares with forgetting, contact latching, clipped &gt;= 0)">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="abs.Sigma[6]" valueReference="131" causality="output" variability="continuous" initial="calculated" description="Estimated effective environment stiffness, abs axis 6 (docs/methods.md E.4; recursive least squares with forgetting, contact latching, clipped &gt;= 0)">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="rel.Sigma[1]" valueReference="132" causality="output" variability="continuous" initial="calculated" description="Estimated effective environment stiffness, rel axis 1 (docs/methods.md E.4; recursive least squares with forgetting, contact latching, clipped &gt;= 0)">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="rel.Sigma[2]" valueReference="133" causality="output" variability="continuous" initial="calculated" description="Estimated effective environment stiffness, rel axis 2 (docs/methods.md E.4; recursive least squares with forgetting, contact latching, clipped &gt;= 0)">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="rel.Sigma[3]" valueReference="134" causality="output" variability="continuous" initial="calculated" description="Estimated effective environment stiffness, rel axis 3 (docs/methods.md E.4; recursive least squares with forgetting, contact latching, clipped &gt;= 0)">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="rel.Sigma[4]" valueReference="135" causality="output" variability="continuous" initial="calculated" description="Estimated effective environment stiffness, rel axis 4 (docs/methods.md E.4; recursive least squares with forgetting, contact latching, clipped &gt;= 0)">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="rel.Sigma[5]" valueReference="136" causality="output" variability="continuous" initial="calculated" description="Estimated effective environment stiffness, rel axis 5 (docs/methods.md E.4; recursive least squares with forgetting, contact latching, clipped &gt;= 0)">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="rel.Sigma[6]" valueReference="137" causality="output" variability="continuous" initial="calculated" description="Estimated effective environment stiffness, rel axis 6 (docs/methods.md E.4; recursive least squares with forgetting, contact latching, clipped &gt;= 0)">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="abs.e[1]" valueReference="138" causality="output" variability="continuous" initial="calculated" description="Task error e_e, abs row 1 (docs/methods.md E.6: nominal minus actual; orientation rows 2 log(q_n q^-1), the relative one in the absolute frame)">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="abs.e[2]" valueReference="139" causality="output" variability="continuous" initial="calculated" description="Task error e_e, abs row 2 (docs/methods.md E.6: nominal minus actual; orientation rows 2 log(q_n q^-1), the relative one in the absolute frame)">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="abs.e[3]" valueReference="140" causality="output" variability="continuous" initial="calculated" description="Task error e_e, abs row 3 (docs/methods.md E.6: nominal minus actual; orientation rows 2 log(q_n q^-1), the relative one in the absolute frame)">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="abs.e[4]" valueReference="141" causality="output" variability="continuous" initial="calculated" description="Task error e_e, abs row 4 (docs/methods.md E.6: nominal minus actual; orientation rows 2 log(q_n q^-1), the relative one in the absolute frame)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="abs.e[5]" valueReference="142" causality="output" variability="continuous" initial="calculated" description="Task error e_e, abs row 5 (docs/methods.md E.6: nominal minus actual; orientation rows 2 log(q_n q^-1), the relative one in the absolute frame)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="abs.e[6]" valueReference="143" causality="output" variability="continuous" initial="calculated" description="Task error e_e, abs row 6 (docs/methods.md E.6: nominal minus actual; orientation rows 2 log(q_n q^-1), the relative one in the absolute frame)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rel.e[1]" valueReference="144" causality="output" variability="continuous" initial="calculated" description="Task error e_e, rel row 1 (docs/methods.md E.6: nominal minus actual; orientation rows 2 log(q_n q^-1), the relative one in the absolute frame)">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="rel.e[2]" valueReference="145" causality="output" variability="continuous" initial="calculated" description="Task error e_e, rel row 2 (docs/methods.md E.6: nominal minus actual; orientation rows 2 log(q_n q^-1), the relative one in the absolute frame)">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="rel.e[3]" valueReference="146" causality="output" variability="continuous" initial="calculated" description="Task error e_e, rel row 3 (docs/methods.md E.6: nominal minus actual; orientation rows 2 log(q_n q^-1), the relative one in the absolute frame)">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="rel.e[4]" valueReference="147" causality="output" variability="continuous" initial="calculated" description="Task error e_e, rel row 4 (docs/methods.md E.6: nominal minus actual; orientation rows 2 log(q_n q^-1), the relative one in the absolute frame)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rel.e[5]" valueReference="148" causality="output" variability="continuous" initial="calculated" description="Task error e_e, rel row 5 (docs/methods.md E.6: nominal minus actual; orientation rows 2 log(q_n q^-1), the relative one in the absolute frame)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rel.e[6]" valueReference="149" causality="output" variability="continuous" initial="calculated" description="Task error e_e, rel row 6 (docs/methods.md E.6: nominal minus actual; orientation rows 2 log(q_n q^-1), the relative one in the absolute frame)">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="saturation_episodes" valueReference="150" causality="output" variability="discrete" initial="calculated" description="Number of torque-saturation episodes so far (rising edges over all joints; each one logged under logStatusWarning)">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="kappa[1]" valueReference="151" causality="parameter" variability="tunable" initial="exact" description="Target stiffness kappa, translational axes of both coordinate sets (docs/methods.md E.5; seed 004 §V: 1000 N/m)">
      <Real unit="N/m" min="0.0" max="1000000.0" start="1000.0"/>
    </ScalarVariable>
    <ScalarVariable name="kappa[2]" valueReference="152" causality="parameter" variability="tunable" initial="exact" description="Target stiffness kappa, rotational axes of both coordinate sets (docs/methods.md E.5; our choice: 300 N m/rad, the seed's rotational refinement stiffness)">
      <Real unit="N.m/rad" min="0.0" max="1000000.0" start="300.0"/>
    </ScalarVariable>
    <ScalarVariable name="K_min[1]" valueReference="153" causality="parameter" variability="tunable" initial="exact" description="Lower stiffness bound K_min, translational axes of both coordinate sets (docs/methods.md E.5; seed 004 §V: 100 N/m)">
      <Real unit="N/m" min="0.0" max="1000000.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="K_min[2]" valueReference="154" causality="parameter" variability="tunable" initial="exact" description="Lower stiffness bound K_min, rotational axes of both coordinate sets (docs/methods.md E.5; our choice: 30 N m/rad, the seed's 10:1 ratio)">
      <Real unit="N.m/rad" min="0.0" max="1000000.0" start="30.0"/>
    </ScalarVariable>
    <ScalarVariable name="mass[1]" valueReference="155" causality="parameter" variability="tunable" initial="exact" description="Apparent mass M_d of the target impedance, translational axes: D = 2 xi sqrt(K M_d) and v_dot* = v_dot_n + M_d^-1 (D e_dot + K e) + ... (docs/methods.md E.5-E.6; our choice: 2 kg, 0.05 kg m2, near the pair's task-space inertia)">
      <Real unit="kg" min="0.0" max="10000.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="mass[2]" valueReference="156" causality="parameter" variability="tunable" initial="exact" description="Apparent mass M_d of the target impedance, rotational axes: D = 2 xi sqrt(K M_d) and v_dot* = v_dot_n + M_d^-1 (D e_dot + K e) + ... (docs/methods.md E.5-E.6; our choice: 2 kg, 0.05 kg m2, near the pair's task-space inertia)">
      <Real unit="kg.m2" min="0.0" max="10000.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="xi" valueReference="157" causality="parameter" variability="tunable" initial="exact" description="Damping ratio xi of D = 2 xi sqrt(K M_d), &gt; 0 (docs/methods.md E.5; 1 = critical)">
      <Real unit="1" min="0.0" max="100.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="lambda" valueReference="158" causality="parameter" variability="tunable" initial="exact" description="Damping lambda of the inertia-weighted pseudo-inverse J_e+ = H^-1 J_e^T (J_e H^-1 J_e^T + lambda I)^-1, &gt; 0 (docs/methods.md E.6)">
      <Real unit="1" min="0.0" max="1000.0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="K_n" valueReference="159" causality="parameter" variability="tunable" initial="exact" description="Null-space gain K_n of H_e N_e K_n (theta_dot_0 - theta_dot) (docs/methods.md E.6)">
      <Real unit="1/s" min="0.0" max="10000.0" start="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="K_f" valueReference="160" causality="parameter" variability="tunable" initial="exact" description="Force feedback gain g_f (dimensionless; the term is g_f M_d^-1 (F_e - F_e,d) with both wrenches applied to the robot, i.e. the seed's K_f (F_e,d - F_e) in its force-by-the-robot sign, docs/methods.md E.6); 1 gives the static stiffness K, 0 = no force term">
      <Real unit="1" min="0.0" max="1000.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="k_jl" valueReference="161" causality="parameter" variability="tunable" initial="exact" description="Gain k0 [kg.m2/s] of the joint-limit velocity theta_dot_0 = -k0 N H^-1 grad c(q), c = 1/2 sum((q_i - mid_i)/half_range_i)^2, N the self-motion projector of the unweighted abs/rel task (docs/methods.md E.6)">
      <Real unit="1" min="0.0" max="1000.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_s" valueReference="162" causality="parameter" variability="tunable" initial="exact" description="Forgetting factor alpha_s of the stiffness estimator, in (0, 1] (docs/methods.md E.4; 0.995 = 0.2 s window at 1 kHz)">
      <Real unit="1" min="0.0" max="1.0" start="0.995"/>
    </ScalarVariable>
    <ScalarVariable name="contact_threshold" valueReference="163" causality="parameter" variability="tunable" initial="exact" description="Force norm that starts a contact and latches its position p_0 in the stiffness estimator (docs/methods.md E.4)">
      <Real unit="N" min="0.0" max="10000.0" start="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="release_threshold" valueReference="164" causality="parameter" variability="tunable" initial="exact" description="Force norm below which the contact ends (hysteresis; &lt; contact_threshold) (docs/methods.md E.4)">
      <Real unit="N" min="0.0" max="10000.0" start="2.5"/>
    </ScalarVariable>
    <ScalarVariable name="tool_offset[1]" valueReference="165" causality="parameter" variability="fixed" initial="exact" description="Constant tool offset o (w): arm 2's orientation enters the coordinates as q2 * o (docs/methods.md E.1; keeps the relative angle of facing tools away from 180 degrees); must equal the BimanualDmp model's offset. Default: 180 degrees about the flange x axis">
      <Real unit="1" min="-1.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tool_offset[2]" valueReference="166" causality="parameter" variability="fixed" initial="exact" description="Constant tool offset o (x): arm 2's orientation enters the coordinates as q2 * o (docs/methods.md E.1; keeps the relative angle of facing tools away from 180 degrees); must equal the BimanualDmp model's offset. Default: 180 degrees about the flange x axis">
      <Real unit="1" min="-1.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="tool_offset[3]" valueReference="167" causality="parameter" variability="fixed" initial="exact" description="Constant tool offset o (y): arm 2's orientation enters the coordinates as q2 * o (docs/methods.md E.1; keeps the relative angle of facing tools away from 180 degrees); must equal the BimanualDmp model's offset. Default: 180 degrees about the flange x axis">
      <Real unit="1" min="-1.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tool_offset[4]" valueReference="168" causality="parameter" variability="fixed" initial="exact" description="Constant tool offset o (z): arm 2's orientation enters the coordinates as q2 * o (docs/methods.md E.1; keeps the relative angle of facing tools away from 180 degrees); must equal the BimanualDmp model's offset. Default: 180 degrees about the flange x axis">
      <Real unit="1" min="-1.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rig" valueReference="169" causality="parameter" variability="fixed" initial="exact" description="The two-arm rig (nominal H_e, h_e, kinematics): the name of a rig description packed in resources/robots/ (rig_lwr2)">
      <String start="rig_lwr2"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_profile" valueReference="170" causality="parameter" variability="fixed" initial="exact" description="Encoded stiffness profile Sigma(x) (JSON written by `skillfmu learn sigma-profile`, docs/methods.md E.4-E.5): a path, or a file name in resources/; empty = none (adapt_stiffness then keeps K = kappa and warns); a regular file of at most 64 MiB">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="arm1.payload_mass" valueReference="171" causality="parameter" variability="fixed" initial="exact" description="Mass of the tool / part held by arm1 beyond its F/T sensor, added to the nominal model's last link (its weight and inertia are then compensated; the sensor does not see them)">
      <Real unit="kg" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.payload_com[1]" valueReference="172" causality="parameter" variability="fixed" initial="exact" description="Centre of mass of arm1's payload in its flange frame, x">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.payload_com[2]" valueReference="173" causality="parameter" variability="fixed" initial="exact" description="Centre of mass of arm1's payload in its flange frame, y">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.payload_com[3]" valueReference="174" causality="parameter" variability="fixed" initial="exact" description="Centre of mass of arm1's payload in its flange frame, z">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.payload_inertia[1]" valueReference="175" causality="parameter" variability="fixed" initial="exact" description="Principal moment of inertia of arm1's payload about its centre of mass, flange-frame axis x (0 = point mass)">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.payload_inertia[2]" valueReference="176" causality="parameter" variability="fixed" initial="exact" description="Principal moment of inertia of arm1's payload about its centre of mass, flange-frame axis y (0 = point mass)">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.payload_inertia[3]" valueReference="177" causality="parameter" variability="fixed" initial="exact" description="Principal moment of inertia of arm1's payload about its centre of mass, flange-frame axis z (0 = point mass)">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.payload_mass" valueReference="178" causality="parameter" variability="fixed" initial="exact" description="Mass of the tool / part held by arm2 beyond its F/T sensor, added to the nominal model's last link (its weight and inertia are then compensated; the sensor does not see them)">
      <Real unit="kg" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.payload_com[1]" valueReference="179" causality="parameter" variability="fixed" initial="exact" description="Centre of mass of arm2's payload in its flange frame, x">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.payload_com[2]" valueReference="180" causality="parameter" variability="fixed" initial="exact" description="Centre of mass of arm2's payload in its flange frame, y">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.payload_com[3]" valueReference="181" causality="parameter" variability="fixed" initial="exact" description="Centre of mass of arm2's payload in its flange frame, z">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.payload_inertia[1]" valueReference="182" causality="parameter" variability="fixed" initial="exact" description="Principal moment of inertia of arm2's payload about its centre of mass, flange-frame axis x (0 = point mass)">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.payload_inertia[2]" valueReference="183" causality="parameter" variability="fixed" initial="exact" description="Principal moment of inertia of arm2's payload about its centre of mass, flange-frame axis y (0 = point mass)">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.payload_inertia[3]" valueReference="184" causality="parameter" variability="fixed" initial="exact" description="Principal moment of inertia of arm2's payload about its centre of mass, flange-frame axis z (0 = point mass)">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="estimator_filter" valueReference="185" causality="parameter" variability="tunable" initial="exact" description="Time constant of the first-order low-pass of the abs/rel wrench fed to the stiffness estimator (the law uses the raw wrench); 0 = raw. Default 10 ms: with raw MuJoCo contact forces Sigma along the bore was ~7.7e3 instead of ~600 N/m (docs/methods.md E.4)">
      <Real unit="s" min="0.0" max="10.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="wa_blend_time" valueReference="186" causality="parameter" variability="tunable" initial="exact" description="At a step whose W_a differs from the previous step's, the absolute reference is re-anchored to the actual absolute pose and blended back to abs.*_ref by minimum jerk over this time; 0 = no re-anchoring (docs/methods.md E.6)">
      <Real unit="s" min="0.0" max="100.0" start="0.5"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
      <Unknown index="145" dependencies=""/>
      <Unknown index="146" dependencies=""/>
      <Unknown index="147" dependencies=""/>
      <Unknown index="148" dependencies=""/>
      <Unknown index="149" dependencies=""/>
      <Unknown index="150" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="145"/>
      <Unknown index="146"/>
      <Unknown index="147"/>
      <Unknown index="148"/>
      <Unknown index="149"/>
      <Unknown index="150"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
