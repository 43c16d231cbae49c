<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="MujocoPlant"
  guid="{3c0b9b3e-7a51-4f0e-b6d2-5e8a1f4c9d07}"
  description="MuJoCo (4.0.1, shipped in binaries/) simulating the MJCF scene in resources/: an arm driven by joint torques, with an external push, measured joint state, flange pose and twist and the wrench on the tool from force/torque sensors. Each fmi2DoStep(t, h) holds the inputs and takes h / timestep physics sub-steps; the outputs are the state at t + h. A plant: outputs depend on the state only (no direct feedthrough)."
  author="skillfmu"
  version="0.1.0"
  generationTool="skillfmu"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="MujocoPlant"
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
  <VendorAnnotations>
    <Tool name="skillfmu">
      <JointBuild joints="6">
        <Variable name="q0[1]" start="0.0"/>
        <Variable name="q0[2]" start="-1.2"/>
        <Variable name="q0[3]" start="1.5"/>
        <Variable name="q0[4]" start="-1.9"/>
        <Variable name="q0[5]" start="-1.57"/>
        <Variable name="q0[6]" start="0.3"/>
        <Variable name="scene" start="scene.xml" description="The MJCF scene, a path relative to resources/ (default scene.xml: the UR5e's from robots/ur5e.json, skillfmu robot mjcf); README 'MujocoPlant' lists the names a scene must have (the scene file itself; MuJoCo reads its includes and meshes); a regular file of at most 64 MiB"/>
      </JointBuild>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="scene" valueReference="0" causality="parameter" variability="fixed" initial="exact" description="The MJCF scene, a path relative to resources/ (default scene.xml: the WAM's from robots/wam.json, skillfmu robot mjcf); README 'MujocoPlant' lists the names a scene must have (the scene file itself; MuJoCo reads its includes and meshes); a regular file of at most 64 MiB">
      <String start="scene.xml"/>
    </ScalarVariable>
    <ScalarVariable name="timestep" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Physics time step of MuJoCo (overrides the scene's option timestep); every communication step must be a whole multiple of it and is taken in that many sub-steps (mj_step1 + mj_step2 = mj_step)">
      <Real unit="s" min="1e-06" max="0.1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="q0[1]" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm joint 1 (the joint of actuator 1)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="q0[2]" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm joint 2 (the joint of actuator 2)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="q0[3]" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm joint 3 (the joint of actuator 3)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="q0[4]" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm joint 4 (the joint of actuator 4)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="1.6"/>
    </ScalarVariable>
    <ScalarVariable name="q0[5]" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm joint 5 (the joint of actuator 5)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="-0.3"/>
    </ScalarVariable>
    <ScalarVariable name="q0[6]" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm joint 6 (the joint of actuator 6)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="q0[7]" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="Initial position of arm joint 7 (the joint of actuator 7)">
      <Real unit="rad" min="-12.566370614359172" max="12.566370614359172" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="qd0[1]" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm joint 1">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd0[2]" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm joint 2">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd0[3]" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm joint 3">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd0[4]" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm joint 4">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd0[5]" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm joint 5">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd0[6]" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm joint 6">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd0[7]" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="Initial velocity of arm joint 7">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mass_scale" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="Model error study: multiplies mass and inertia (about the COM) of every body that carries an arm joint; COM positions, kinematics and the other bodies unchanged (1: the scene as written)">
      <Real unit="1" min="0.01" max="100.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="payload.mass" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="Mass of body 'payload' (rigid at arm flange, not measured by its F/T sensor; 0: none); the scene must have that body when this is &gt; 0">
      <Real unit="kg" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="payload.com[1]" valueReference="18" causality="parameter" variability="fixed" initial="exact" description="Payload centre of mass, x, in the body 'payload' (= flange) frame">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="payload.com[2]" valueReference="19" causality="parameter" variability="fixed" initial="exact" description="Payload centre of mass, y, in the body 'payload' (= flange) frame">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="payload.com[3]" valueReference="20" causality="parameter" variability="fixed" initial="exact" description="Payload centre of mass, z, in the body 'payload' (= flange) frame">
      <Real unit="m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="payload.inertia[1]" valueReference="21" causality="parameter" variability="fixed" initial="exact" description="Payload principal moment Ixx about its centre of mass, flange axes">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="payload.inertia[2]" valueReference="22" causality="parameter" variability="fixed" initial="exact" description="Payload principal moment Iyy about its centre of mass, flange axes">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="payload.inertia[3]" valueReference="23" causality="parameter" variability="fixed" initial="exact" description="Payload principal moment Izz about its centre of mass, flange axes">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_body" valueReference="24" causality="parameter" variability="fixed" initial="exact" description="The body that push.f / push.m and the scheduled push act on (default: the tool at the flange, whose F/T sensor then measures the push)">
      <String start="tool"/>
    </ScalarVariable>
    <ScalarVariable name="f_ext_filter" valueReference="25" causality="parameter" variability="fixed" initial="exact" description="Time constant T of the first-order low-pass filter on the measured wrench f_ext, m_ext, sampled at the physics step: y += a (s - y), a = 1 - exp(-timestep / T), starting at the initial reading; 0: the raw sensor">
      <Real unit="s" min="0.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.t0" valueReference="26" causality="parameter" variability="fixed" initial="exact" description="Scheduled push (so a scenario needs no signal source): start time">
      <Real unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.duration" valueReference="27" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: length (0: no scheduled push)">
      <Real unit="s" min="0.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.ramp" valueReference="28" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: raised-cosine ramp time at both ends, w = (1 - cos(pi x)) / 2 (0: rectangular); evaluated at each physics step's start time">
      <Real unit="s" min="0.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.f[1]" valueReference="29" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: force x at full weight, world axes, added to push.f">
      <Real unit="N" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.f[2]" valueReference="30" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: force y at full weight, world axes, added to push.f">
      <Real unit="N" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.f[3]" valueReference="31" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: force z at full weight, world axes, added to push.f">
      <Real unit="N" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.m[1]" valueReference="32" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: torque about x at full weight, world axes, added to push.m">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.m[2]" valueReference="33" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: torque about y at full weight, world axes, added to push.m">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push_schedule.m[3]" valueReference="34" causality="parameter" variability="fixed" initial="exact" description="Scheduled push: torque about z at full weight, world axes, added to push.m">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau[1]" valueReference="35" causality="input" variability="continuous" description="Torque of the motor of arm joint 1 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau[2]" valueReference="36" causality="input" variability="continuous" description="Torque of the motor of arm joint 2 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau[3]" valueReference="37" causality="input" variability="continuous" description="Torque of the motor of arm joint 3 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau[4]" valueReference="38" causality="input" variability="continuous" description="Torque of the motor of arm joint 4 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau[5]" valueReference="39" causality="input" variability="continuous" description="Torque of the motor of arm joint 5 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau[6]" valueReference="40" causality="input" variability="continuous" description="Torque of the motor of arm joint 6 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau[7]" valueReference="41" causality="input" variability="continuous" description="Torque of the motor of arm joint 7 (MuJoCo ctrl, clipped by the scene's ctrlrange); held over each communication step">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push.f[1]" valueReference="42" causality="input" variability="continuous" description="External force on body push_body at its centre of mass, x, world axes (MuJoCo xfrc_applied); held over each communication step">
      <Real unit="N" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push.f[2]" valueReference="43" causality="input" variability="continuous" description="External force on body push_body at its centre of mass, y, world axes (MuJoCo xfrc_applied); held over each communication step">
      <Real unit="N" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push.f[3]" valueReference="44" causality="input" variability="continuous" description="External force on body push_body at its centre of mass, z, world axes (MuJoCo xfrc_applied); held over each communication step">
      <Real unit="N" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push.m[1]" valueReference="45" causality="input" variability="continuous" description="External torque on body push_body, about x, world axes">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push.m[2]" valueReference="46" causality="input" variability="continuous" description="External torque on body push_body, about y, world axes">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="push.m[3]" valueReference="47" causality="input" variability="continuous" description="External torque on body push_body, about z, world axes">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q[1]" valueReference="48" causality="output" variability="continuous" initial="calculated" description="Position of arm joint 1 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="49" causality="output" variability="continuous" initial="calculated" description="Position of arm joint 2 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="50" causality="output" variability="continuous" initial="calculated" description="Position of arm joint 3 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q[4]" valueReference="51" causality="output" variability="continuous" initial="calculated" description="Position of arm joint 4 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q[5]" valueReference="52" causality="output" variability="continuous" initial="calculated" description="Position of arm joint 5 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q[6]" valueReference="53" causality="output" variability="continuous" initial="calculated" description="Position of arm joint 6 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q[7]" valueReference="54" causality="output" variability="continuous" initial="calculated" description="Position of arm joint 7 at the communication point">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="qd[1]" valueReference="55" causality="output" variability="continuous" initial="calculated" description="Velocity of arm joint 1">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[2]" valueReference="56" causality="output" variability="continuous" initial="calculated" description="Velocity of arm joint 2">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[3]" valueReference="57" causality="output" variability="continuous" initial="calculated" description="Velocity of arm joint 3">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[4]" valueReference="58" causality="output" variability="continuous" initial="calculated" description="Velocity of arm joint 4">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[5]" valueReference="59" causality="output" variability="continuous" initial="calculated" description="Velocity of arm joint 5">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[6]" valueReference="60" causality="output" variability="continuous" initial="calculated" description="Velocity of arm joint 6">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[7]" valueReference="61" causality="output" variability="continuous" initial="calculated" description="Velocity of arm joint 7">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="p[1]" valueReference="62" causality="output" variability="continuous" initial="calculated" description="Position of site 'flange', x, world frame">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[2]" valueReference="63" causality="output" variability="continuous" initial="calculated" description="Position of site 'flange', y, world frame">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[3]" valueReference="64" causality="output" variability="continuous" initial="calculated" description="Position of site 'flange', z, world frame">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="quat[1]" valueReference="65" causality="output" variability="continuous" initial="calculated" description="Orientation of site 'flange' in the world, unit quaternion w (w, x, y, z)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="quat[2]" valueReference="66" causality="output" variability="continuous" initial="calculated" description="Orientation of site 'flange' in the world, unit quaternion x (w, x, y, z)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="quat[3]" valueReference="67" causality="output" variability="continuous" initial="calculated" description="Orientation of site 'flange' in the world, unit quaternion y (w, x, y, z)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="quat[4]" valueReference="68" causality="output" variability="continuous" initial="calculated" description="Orientation of site 'flange' in the world, unit quaternion z (w, x, y, z)">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="v[1]" valueReference="69" causality="output" variability="continuous" initial="calculated" description="Linear velocity of arm flange origin, x, world axes">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v[2]" valueReference="70" causality="output" variability="continuous" initial="calculated" description="Linear velocity of arm flange origin, y, world axes">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v[3]" valueReference="71" causality="output" variability="continuous" initial="calculated" description="Linear velocity of arm flange origin, z, world axes">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[1]" valueReference="72" causality="output" variability="continuous" initial="calculated" description="Angular velocity of arm flange, x, world axes">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[2]" valueReference="73" causality="output" variability="continuous" initial="calculated" description="Angular velocity of arm flange, y, world axes">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[3]" valueReference="74" causality="output" variability="continuous" initial="calculated" description="Angular velocity of arm flange, z, world axes">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="f_ext[1]" valueReference="75" causality="output" variability="continuous" initial="calculated" description="Force the environment applies TO body 'tool' (contacts, pushes), x, world axes: the sensor flange_force at site 'ft' (sign-flipped, rotated to world), filtered by f_ext_filter; sampled in the last physics sub-step (one physics step old)">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_ext[2]" valueReference="76" causality="output" variability="continuous" initial="calculated" description="Force the environment applies TO body 'tool' (contacts, pushes), y, world axes: the sensor flange_force at site 'ft' (sign-flipped, rotated to world), filtered by f_ext_filter; sampled in the last physics sub-step (one physics step old)">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_ext[3]" valueReference="77" causality="output" variability="continuous" initial="calculated" description="Force the environment applies TO body 'tool' (contacts, pushes), z, world axes: the sensor flange_force at site 'ft' (sign-flipped, rotated to world), filtered by f_ext_filter; sampled in the last physics sub-step (one physics step old)">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="m_ext[1]" valueReference="78" causality="output" variability="continuous" initial="calculated" description="Torque the environment applies TO body 'tool' about site 'ft', x, world axes (sensor flange_torque, as f_ext)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="m_ext[2]" valueReference="79" causality="output" variability="continuous" initial="calculated" description="Torque the environment applies TO body 'tool' about site 'ft', y, world axes (sensor flange_torque, as f_ext)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="m_ext[3]" valueReference="80" causality="output" variability="continuous" initial="calculated" description="Torque the environment applies TO body 'tool' about site 'ft', z, world axes (sensor flange_torque, as f_ext)">
      <Real unit="N.m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
    </Outputs>
    <InitialUnknowns>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
