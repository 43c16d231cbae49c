<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="MujocoPlantBimanual"
  guid="{8e4d2a61-0c3f-4b7a-9d15-2f6e8b1c4a93}"
  description="MuJoCo (4.0.1, shipped in binaries/) simulating the MJCF scene in resources/: two arms (a rig) driven by joint torques, with an external push, measured joint state, flange pose and twist and the wrench on the tool from force/torque sensors. Each fmi2DoStep(t, h) holds the inputs and takes h / timestep physics sub-steps; the outputs are the state at t + h. A plant: outputs depend on the state only (no direct feedthrough)."
  author="skillfmu"
  version="0.1.0"
  generationTool="skillfmu"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="MujocoPlantBimanual"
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
    <Unit name="1"/>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle calls (instantiate, set-up, initialization, terminate, reset), loading the MuJoCo library and the scene"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error: a scene that does not compile, a missing actuator/site/body/sensor, a diverging simulation (MuJoCo's message), a step that is not a whole multiple of timestep"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="scene" valueReference="0" causality="parameter" variability="fixed" initial="exact" description="The MJCF scene, a path relative to resources/ (default scene.xml: the two LWR-4 arms of robots/rig_lwr2.json, skillfmu robot mjcf --rig); README 'MujocoPlant' lists the names a scene must have (the scene file itself; MuJoCo reads its includes and meshes); a regular file of at most 64 MiB">
      <String start="scene.xml"/>
    </ScalarVariable>
    <ScalarVariable name="timestep" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Physics time step of MuJoCo (overrides the scene's option timestep); every communication step must be a whole multiple of it and is taken in that many sub-steps (mj_step1 + mj_step2 = mj_step)">
      <Real unit="s" min="1e-06" max="0.1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q0[1]" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm 1's joint 1 (the joint of actuator 1)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-1.627912"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q0[2]" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm 1's joint 2 (the joint of actuator 2)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="1.579557"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q0[3]" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm 1's joint 3 (the joint of actuator 3)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.087555"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q0[4]" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm 1's joint 4 (the joint of actuator 4)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-1.169725"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q0[5]" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm 1's joint 5 (the joint of actuator 5)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-0.225691"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q0[6]" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm 1's joint 6 (the joint of actuator 6)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.401433"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q0[7]" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm 1's joint 7 (the joint of actuator 7)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-1.03702"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd0[1]" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm 1's joint 1">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd0[2]" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm 1's joint 2">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd0[3]" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm 1's joint 3">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd0[4]" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm 1's joint 4">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd0[5]" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm 1's joint 5">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd0[6]" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm 1's joint 6">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd0[7]" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm 1's joint 7">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q0[1]" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm 2's joint 1 (the joint of actuator 8)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-1.382684"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q0[2]" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm 2's joint 2 (the joint of actuator 9)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="1.604651"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q0[3]" valueReference="18" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm 2's joint 3 (the joint of actuator 10)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-0.290527"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q0[4]" valueReference="19" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm 2's joint 4 (the joint of actuator 11)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-1.169725"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q0[5]" valueReference="20" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm 2's joint 5 (the joint of actuator 12)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.696005"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q0[6]" valueReference="21" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm 2's joint 6 (the joint of actuator 13)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.462878"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q0[7]" valueReference="22" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm 2's joint 7 (the joint of actuator 14)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.743711"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd0[1]" valueReference="23" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm 2's joint 1">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd0[2]" valueReference="24" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm 2's joint 2">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd0[3]" valueReference="25" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm 2's joint 3">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd0[4]" valueReference="26" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm 2's joint 4">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd0[5]" valueReference="27" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm 2's joint 5">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd0[6]" valueReference="28" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm 2's joint 6">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd0[7]" valueReference="29" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm 2's joint 7">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mass_scale" valueReference="30" causality="parameter" variability="fixed" initial="exact" description="Model error study: multiplies mass and inertia (about the COM) of every body that carries an arm joint; COM positions, kinematics and the other bodies unchanged (1: the scene as written)">
      <Real unit="1" min="0.01" max="100.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.payload.mass" valueReference="31" causality="parameter" variability="fixed" initial="exact" description="Mass of body 'arm1.payload' (rigid at arm 1's flange, not measured by its F/T sensor; 0: none); the scene must have that body when this is &gt; 0">
      <Real unit="kg" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.payload.com[1]" valueReference="32" causality="parameter" variability="fixed" initial="exact" description="Payload centre of mass, x, in the body 'arm1.payload' (= flange) frame">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.payload.com[2]" valueReference="33" causality="parameter" variability="fixed" initial="exact" description="Payload centre of mass, y, in the body 'arm1.payload' (= flange) frame">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.payload.com[3]" valueReference="34" causality="parameter" variability="fixed" initial="exact" description="Payload centre of mass, z, in the body 'arm1.payload' (= flange) frame">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.payload.inertia[1]" valueReference="35" causality="parameter" variability="fixed" initial="exact" description="Payload principal moment Ixx about its centre of mass, flange axes">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.payload.inertia[2]" valueReference="36" causality="parameter" variability="fixed" initial="exact" description="Payload principal moment Iyy about its centre of mass, flange axes">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.payload.inertia[3]" valueReference="37" causality="parameter" variability="fixed" initial="exact" description="Payload principal moment Izz about its centre of mass, flange axes">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.payload.mass" valueReference="38" causality="parameter" variability="fixed" initial="exact" description="Mass of body 'arm2.payload' (rigid at arm 2's flange, not measured by its F/T sensor; 0: none); the scene must have that body when this is &gt; 0">
      <Real unit="kg" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.payload.com[1]" valueReference="39" causality="parameter" variability="fixed" initial="exact" description="Payload centre of mass, x, in the body 'arm2.payload' (= flange) frame">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.payload.com[2]" valueReference="40" causality="parameter" variability="fixed" initial="exact" description="Payload centre of mass, y, in the body 'arm2.payload' (= flange) frame">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.payload.com[3]" valueReference="41" causality="parameter" variability="fixed" initial="exact" description="Payload centre of mass, z, in the body 'arm2.payload' (= flange) frame">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.payload.inertia[1]" valueReference="42" causality="parameter" variability="fixed" initial="exact" description="Payload principal moment Ixx about its centre of mass, flange axes">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.payload.inertia[2]" valueReference="43" causality="parameter" variability="fixed" initial="exact" description="Payload principal moment Iyy about its centre of mass, flange axes">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.payload.inertia[3]" valueReference="44" causality="parameter" variability="fixed" initial="exact" description="Payload principal moment Izz about its centre of mass, flange axes">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_body" valueReference="45" causality="parameter" variability="fixed" initial="exact" description="The body that push.f / push.m and the scheduled push act on (default: the tool at the flange, whose F/T sensor then measures the push)">
      <String start="arm1.tool"/>
    </ScalarVariable>
    <ScalarVariable name="f_ext_filter" valueReference="46" causality="parameter" variability="fixed" initial="exact" description="Time constant T of the first-order low-pass filter on the measured wrench f_ext, m_ext, sampled at the physics step: y += a (s - y), a = 1 - exp(-timestep / T), starting at the initial reading; 0: the raw sensor">
      <Real unit="s" min="0.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.t0" valueReference="47" causality="parameter" variability="fixed" initial="exact" description="Scheduled push (so a scenario needs no signal source): start time">
      <Real unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.duration" valueReference="48" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: length (0: no scheduled push)">
      <Real unit="s" min="0.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.ramp" valueReference="49" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: raised-cosine ramp time at both ends, w = (1 - cos(pi x)) / 2 (0: rectangular); evaluated at each physics step's start time">
      <Real unit="s" min="0.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.f[1]" valueReference="50" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: force x at full weight, world axes, added to push.f">
      <Real unit="N" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.f[2]" valueReference="51" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: force y at full weight, world axes, added to push.f">
      <Real unit="N" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.f[3]" valueReference="52" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: force z at full weight, world axes, added to push.f">
      <Real unit="N" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.m[1]" valueReference="53" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: torque about x at full weight, world axes, added to push.m">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.m[2]" valueReference="54" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: torque about y at full weight, world axes, added to push.m">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.m[3]" valueReference="55" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: torque about z at full weight, world axes, added to push.m">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.tau[1]" valueReference="56" causality="input" variability="continuous" description="Torque of the motor of arm 1's joint 1 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.tau[2]" valueReference="57" causality="input" variability="continuous" description="Torque of the motor of arm 1's joint 2 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.tau[3]" valueReference="58" causality="input" variability="continuous" description="Torque of the motor of arm 1's joint 3 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.tau[4]" valueReference="59" causality="input" variability="continuous" description="Torque of the motor of arm 1's joint 4 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.tau[5]" valueReference="60" causality="input" variability="continuous" description="Torque of the motor of arm 1's joint 5 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.tau[6]" valueReference="61" causality="input" variability="continuous" description="Torque of the motor of arm 1's joint 6 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.tau[7]" valueReference="62" causality="input" variability="continuous" description="Torque of the motor of arm 1's joint 7 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.tau[1]" valueReference="63" causality="input" variability="continuous" description="Torque of the motor of arm 2's joint 1 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.tau[2]" valueReference="64" causality="input" variability="continuous" description="Torque of the motor of arm 2's joint 2 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.tau[3]" valueReference="65" causality="input" variability="continuous" description="Torque of the motor of arm 2's joint 3 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.tau[4]" valueReference="66" causality="input" variability="continuous" description="Torque of the motor of arm 2's joint 4 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.tau[5]" valueReference="67" causality="input" variability="continuous" description="Torque of the motor of arm 2's joint 5 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.tau[6]" valueReference="68" causality="input" variability="continuous" description="Torque of the motor of arm 2's joint 6 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.tau[7]" valueReference="69" causality="input" variability="continuous" description="Torque of the motor of arm 2's joint 7 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push.f[1]" valueReference="70" causality="input" variability="continuous" description="External force on body push_body at its centre of mass, x, world axes (MuJoCo xfrc_applied); held over each communication step">
      <Real unit="N" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push.f[2]" valueReference="71" causality="input" variability="continuous" description="External force on body push_body at its centre of mass, y, world axes (MuJoCo xfrc_applied); held over each communication step">
      <Real unit="N" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push.f[3]" valueReference="72" causality="input" variability="continuous" description="External force on body push_body at its centre of mass, z, world axes (MuJoCo xfrc_applied); held over each communication step">
      <Real unit="N" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push.m[1]" valueReference="73" causality="input" variability="continuous" description="External torque on body push_body, about x, world axes">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push.m[2]" valueReference="74" causality="input" variability="continuous" description="External torque on body push_body, about y, world axes">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push.m[3]" valueReference="75" causality="input" variability="continuous" description="External torque on body push_body, about z, world axes">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q[1]" valueReference="76" causality="output" variability="continuous" initial="calculated" description="Position of arm 1's joint 1 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q[2]" valueReference="77" causality="output" variability="continuous" initial="calculated" description="Position of arm 1's joint 2 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q[3]" valueReference="78" causality="output" variability="continuous" initial="calculated" description="Position of arm 1's joint 3 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q[4]" valueReference="79" causality="output" variability="continuous" initial="calculated" description="Position of arm 1's joint 4 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q[5]" valueReference="80" causality="output" variability="continuous" initial="calculated" description="Position of arm 1's joint 5 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q[6]" valueReference="81" causality="output" variability="continuous" initial="calculated" description="Position of arm 1's joint 6 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.q[7]" valueReference="82" causality="output" variability="continuous" initial="calculated" description="Position of arm 1's joint 7 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd[1]" valueReference="83" causality="output" variability="continuous" initial="calculated" description="Velocity of arm 1's joint 1">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd[2]" valueReference="84" causality="output" variability="continuous" initial="calculated" description="Velocity of arm 1's joint 2">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd[3]" valueReference="85" causality="output" variability="continuous" initial="calculated" description="Velocity of arm 1's joint 3">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd[4]" valueReference="86" causality="output" variability="continuous" initial="calculated" description="Velocity of arm 1's joint 4">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd[5]" valueReference="87" causality="output" variability="continuous" initial="calculated" description="Velocity of arm 1's joint 5">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd[6]" valueReference="88" causality="output" variability="continuous" initial="calculated" description="Velocity of arm 1's joint 6">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.qd[7]" valueReference="89" causality="output" variability="continuous" initial="calculated" description="Velocity of arm 1's joint 7">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.p[1]" valueReference="90" causality="output" variability="continuous" initial="calculated" description="Position of site 'arm1.flange', x, world frame">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.p[2]" valueReference="91" causality="output" variability="continuous" initial="calculated" description="Position of site 'arm1.flange', y, world frame">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.p[3]" valueReference="92" causality="output" variability="continuous" initial="calculated" description="Position of site 'arm1.flange', z, world frame">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.quat[1]" valueReference="93" causality="output" variability="continuous" initial="calculated" description="Orientation of site 'arm1.flange' in the world, unit quaternion w (w, x, y, z)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.quat[2]" valueReference="94" causality="output" variability="continuous" initial="calculated" description="Orientation of site 'arm1.flange' in the world, unit quaternion x (w, x, y, z)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.quat[3]" valueReference="95" causality="output" variability="continuous" initial="calculated" description="Orientation of site 'arm1.flange' in the world, unit quaternion y (w, x, y, z)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.quat[4]" valueReference="96" causality="output" variability="continuous" initial="calculated" description="Orientation of site 'arm1.flange' in the world, unit quaternion z (w, x, y, z)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.v[1]" valueReference="97" causality="output" variability="continuous" initial="calculated" description="Linear velocity of arm 1's flange origin, x, world axes">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.v[2]" valueReference="98" causality="output" variability="continuous" initial="calculated" description="Linear velocity of arm 1's flange origin, y, world axes">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.v[3]" valueReference="99" causality="output" variability="continuous" initial="calculated" description="Linear velocity of arm 1's flange origin, z, world axes">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.omega[1]" valueReference="100" causality="output" variability="continuous" initial="calculated" description="Angular velocity of arm 1's flange, x, world axes">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.omega[2]" valueReference="101" causality="output" variability="continuous" initial="calculated" description="Angular velocity of arm 1's flange, y, world axes">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.omega[3]" valueReference="102" causality="output" variability="continuous" initial="calculated" description="Angular velocity of arm 1's flange, z, world axes">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.f_ext[1]" valueReference="103" causality="output" variability="continuous" initial="calculated" description="Force the environment applies TO body 'arm1.tool' (contacts, pushes), x, world axes: the sensor arm1.flange_force at site 'arm1.ft' (sign-flipped, rotated to world), filtered by f_ext_filter; sampled in the last physics sub-step (one physics step old)">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.f_ext[2]" valueReference="104" causality="output" variability="continuous" initial="calculated" description="Force the environment applies TO body 'arm1.tool' (contacts, pushes), y, world axes: the sensor arm1.flange_force at site 'arm1.ft' (sign-flipped, rotated to world), filtered by f_ext_filter; sampled in the last physics sub-step (one physics step old)">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.f_ext[3]" valueReference="105" causality="output" variability="continuous" initial="calculated" description="Force the environment applies TO body 'arm1.tool' (contacts, pushes), z, world axes: the sensor arm1.flange_force at site 'arm1.ft' (sign-flipped, rotated to world), filtered by f_ext_filter; sampled in the last physics sub-step (one physics step old)">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.m_ext[1]" valueReference="106" causality="output" variability="continuous" initial="calculated" description="Torque the environment applies TO body 'arm1.tool' about site 'arm1.ft', x, world axes (sensor arm1.flange_torque, as f_ext)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.m_ext[2]" valueReference="107" causality="output" variability="continuous" initial="calculated" description="Torque the environment applies TO body 'arm1.tool' about site 'arm1.ft', y, world axes (sensor arm1.flange_torque, as f_ext)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm1.m_ext[3]" valueReference="108" causality="output" variability="continuous" initial="calculated" description="Torque the environment applies TO body 'arm1.tool' about site 'arm1.ft', z, world axes (sensor arm1.flange_torque, as f_ext)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q[1]" valueReference="109" causality="output" variability="continuous" initial="calculated" description="Position of arm 2's joint 1 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q[2]" valueReference="110" causality="output" variability="continuous" initial="calculated" description="Position of arm 2's joint 2 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q[3]" valueReference="111" causality="output" variability="continuous" initial="calculated" description="Position of arm 2's joint 3 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q[4]" valueReference="112" causality="output" variability="continuous" initial="calculated" description="Position of arm 2's joint 4 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q[5]" valueReference="113" causality="output" variability="continuous" initial="calculated" description="Position of arm 2's joint 5 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q[6]" valueReference="114" causality="output" variability="continuous" initial="calculated" description="Position of arm 2's joint 6 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.q[7]" valueReference="115" causality="output" variability="continuous" initial="calculated" description="Position of arm 2's joint 7 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd[1]" valueReference="116" causality="output" variability="continuous" initial="calculated" description="Velocity of arm 2's joint 1">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd[2]" valueReference="117" causality="output" variability="continuous" initial="calculated" description="Velocity of arm 2's joint 2">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd[3]" valueReference="118" causality="output" variability="continuous" initial="calculated" description="Velocity of arm 2's joint 3">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd[4]" valueReference="119" causality="output" variability="continuous" initial="calculated" description="Velocity of arm 2's joint 4">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd[5]" valueReference="120" causality="output" variability="continuous" initial="calculated" description="Velocity of arm 2's joint 5">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd[6]" valueReference="121" causality="output" variability="continuous" initial="calculated" description="Velocity of arm 2's joint 6">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.qd[7]" valueReference="122" causality="output" variability="continuous" initial="calculated" description="Velocity of arm 2's joint 7">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.p[1]" valueReference="123" causality="output" variability="continuous" initial="calculated" description="Position of site 'arm2.flange', x, world frame">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.p[2]" valueReference="124" causality="output" variability="continuous" initial="calculated" description="Position of site 'arm2.flange', y, world frame">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.p[3]" valueReference="125" causality="output" variability="continuous" initial="calculated" description="Position of site 'arm2.flange', z, world frame">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.quat[1]" valueReference="126" causality="output" variability="continuous" initial="calculated" description="Orientation of site 'arm2.flange' in the world, unit quaternion w (w, x, y, z)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.quat[2]" valueReference="127" causality="output" variability="continuous" initial="calculated" description="Orientation of site 'arm2.flange' in the world, unit quaternion x (w, x, y, z)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.quat[3]" valueReference="128" causality="output" variability="continuous" initial="calculated" description="Orientation of site 'arm2.flange' in the world, unit quaternion y (w, x, y, z)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.quat[4]" valueReference="129" causality="output" variability="continuous" initial="calculated" description="Orientation of site 'arm2.flange' in the world, unit quaternion z (w, x, y, z)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.v[1]" valueReference="130" causality="output" variability="continuous" initial="calculated" description="Linear velocity of arm 2's flange origin, x, world axes">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.v[2]" valueReference="131" causality="output" variability="continuous" initial="calculated" description="Linear velocity of arm 2's flange origin, y, world axes">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.v[3]" valueReference="132" causality="output" variability="continuous" initial="calculated" description="Linear velocity of arm 2's flange origin, z, world axes">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.omega[1]" valueReference="133" causality="output" variability="continuous" initial="calculated" description="Angular velocity of arm 2's flange, x, world axes">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.omega[2]" valueReference="134" causality="output" variability="continuous" initial="calculated" description="Angular velocity of arm 2's flange, y, world axes">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.omega[3]" valueReference="135" causality="output" variability="continuous" initial="calculated" description="Angular velocity of arm 2's flange, z, world axes">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.f_ext[1]" valueReference="136" causality="output" variability="continuous" initial="calculated" description="Force the environment applies TO body 'arm2.tool' (contacts, pushes), x, world axes: the sensor arm2.flange_force at site 'arm2.ft' (sign-flipped, rotated to world), filtered by f_ext_filter; sampled in the last physics sub-step (one physics step old)">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.f_ext[2]" valueReference="137" causality="output" variability="continuous" initial="calculated" description="Force the environment applies TO body 'arm2.tool' (contacts, pushes), y, world axes: the sensor arm2.flange_force at site 'arm2.ft' (sign-flipped, rotated to world), filtered by f_ext_filter; sampled in the last physics sub-step (one physics step old)">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.f_ext[3]" valueReference="138" causality="output" variability="continuous" initial="calculated" description="Force the environment applies TO body 'arm2.tool' (contacts, pushes), z, world axes: the sensor arm2.flange_force at site 'arm2.ft' (sign-flipped, rotated to world), filtered by f_ext_filter; sampled in the last physics sub-step (one physics step old)">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.m_ext[1]" valueReference="139" causality="output" variability="continuous" initial="calculated" description="Torque the environment applies TO body 'arm2.tool' about site 'arm2.ft', x, world axes (sensor arm2.flange_torque, as f_ext)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.m_ext[2]" valueReference="140" causality="output" variability="continuous" initial="calculated" description="Torque the environment applies TO body 'arm2.tool' about site 'arm2.ft', y, world axes (sensor arm2.flange_torque, as f_ext)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="arm2.m_ext[3]" valueReference="141" causality="output" variability="continuous" initial="calculated" description="Torque the environment applies TO body 'arm2.tool' about site 'arm2.ft', z, world axes (sensor arm2.flange_torque, as f_ext)">
      <Real unit="N.m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
    </Outputs>
    <InitialUnknowns>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
