<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="riser_platform" guid="{0ba33b43-8cf1-d372-4125-2104dd8c316f}" description="Spar platform with catenary mooring, lumped-mass riser, LMRP disconnect, winch wire standing in for the tensioner cylinder and the end-stop arrangement: payout rate in, wire tension out (or the reverse). riser-cosim, docs/model.md section 3." author="riser-cosim developers" version="0.1.0" generationTool="riser-cosim fmi2 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="riser_platform" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="false" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
      <DisplayUnit name="N.m/deg" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="kN/m" factor="0.001"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="0.00001"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
      <DisplayUnit name="t" factor="0.001"/>
    </Unit>
    <Unit name="kg/m">
      <BaseUnit kg="1" m="-1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000.0"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
      <DisplayUnit name="cm2" factor="10000.0"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="l" factor="1000.0"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents"/>
    <Category name="logStatusWarning"/>
    <Category name="logStatusDiscard"/>
    <Category name="logStatusError"/>
    <Category name="logStatusFatal"/>
    <Category name="logAll"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="88.0" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="env.rho" valueReference="0" description="Sea water density" causality="parameter" variability="fixed">
      <Real unit="kg/m3" start="1025.0"/>
    </ScalarVariable>
    <ScalarVariable name="env.g" valueReference="1" description="Gravitational acceleration" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="9.80665"/>
    </ScalarVariable>
    <ScalarVariable name="env.depth" valueReference="2" description="Water depth h (seabed at z = -h)" causality="parameter" variability="fixed">
      <Real unit="m" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="waves.height" valueReference="3" description="Regular wave height H (waves.kind = 1)" causality="parameter" variability="fixed">
      <Real unit="m" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="waves.period" valueReference="4" description="Regular wave period T (waves.kind = 1)" causality="parameter" variability="fixed">
      <Real unit="s" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="waves.phase" valueReference="5" description="Regular wave phase at x = 0, t = 0" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="waves.Hs" valueReference="6" description="JONSWAP significant wave height (waves.kind = 2)" causality="parameter" variability="fixed">
      <Real unit="m" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="waves.Tp" valueReference="7" description="JONSWAP peak period (waves.kind = 2)" causality="parameter" variability="fixed">
      <Real unit="s" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="waves.gamma" valueReference="8" description="JONSWAP peak enhancement factor" causality="parameter" variability="fixed">
      <Real unit="1" start="3.3"/>
    </ScalarVariable>
    <ScalarVariable name="waves.ramp_start" valueReference="9" description="Start of the smooth ramp of waves and current" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="waves.ramp_duration" valueReference="10" description="Duration of the ramp (0.5*(1 - cos(pi*s)))" causality="parameter" variability="fixed">
      <Real unit="s" start="8.0"/>
    </ScalarVariable>
    <ScalarVariable name="current.surface_speed" valueReference="11" description="Current at MWL, falling linearly to 0 at the seabed" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="riser.OD" valueReference="12" description="Riser pipe outer diameter" causality="parameter" variability="fixed">
      <Real unit="m" start="0.4064"/>
    </ScalarVariable>
    <ScalarVariable name="riser.wall" valueReference="13" description="Riser pipe wall thickness" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0159"/>
    </ScalarVariable>
    <ScalarVariable name="riser.E" valueReference="14" description="Young&apos;s modulus of the riser steel" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="207000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="riser.density" valueReference="15" description="Density of the riser steel" causality="parameter" variability="fixed">
      <Real unit="kg/m3" start="7850.0"/>
    </ScalarVariable>
    <ScalarVariable name="riser.z_lfj" valueReference="16" description="Height of the lower flex joint (bottom node) at rest" causality="parameter" variability="fixed">
      <Real unit="m" start="-85.0"/>
    </ScalarVariable>
    <ScalarVariable name="riser.z_top" valueReference="17" description="Height of the tension ring (top node) at rest" causality="parameter" variability="fixed">
      <Real unit="m" start="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="riser.Cd" valueReference="18" description="Normal drag coefficient of the riser" causality="parameter" variability="fixed">
      <Real unit="1" start="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="riser.Ca" valueReference="19" description="Normal added-mass coefficient of the riser" causality="parameter" variability="fixed">
      <Real unit="1" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="riser.Cd_axial" valueReference="20" description="Tangential drag coefficient of the riser" causality="parameter" variability="fixed">
      <Real unit="1" start="0.008"/>
    </ScalarVariable>
    <ScalarVariable name="riser.damping_ratio" valueReference="21" description="Axial structural damping as a fraction of a segment&apos;s critical damping (damps the highest, segment-scale modes)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="riser.axial_damping" valueReference="22" description="Structural damping of the first axial mode of the hung-off stack, fraction of critical (period: riser.axial_period)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="mud.density" valueReference="23" description="Density of the riser&apos;s contents (drilling mud); equal to env.rho with mud.initial_level 0: sea water, free-flooding" causality="parameter" variability="fixed">
      <Real unit="kg/m3" start="1025.0"/>
    </ScalarVariable>
    <ScalarVariable name="mud.initial_level" valueReference="24" description="Level of the contents while latched, above MWL (air above it); it drains after the release" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mud.orifice_area" valueReference="25" description="Area of the drainage path through the LMRP after the release" causality="parameter" variability="fixed">
      <Real unit="m2" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="mud.Cd" valueReference="26" description="Discharge coefficient of the drainage path" causality="parameter" variability="fixed">
      <Real unit="1" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="lmrp.mass" valueReference="27" description="LMRP mass" causality="parameter" variability="fixed">
      <Real unit="kg" start="20000.0"/>
    </ScalarVariable>
    <ScalarVariable name="lmrp.volume" valueReference="28" description="LMRP displaced volume" causality="parameter" variability="fixed">
      <Real unit="m3" start="2.55"/>
    </ScalarVariable>
    <ScalarVariable name="lmrp.height" valueReference="29" description="LMRP height (its bottom is this far below the LFJ)" causality="parameter" variability="fixed">
      <Real unit="m" start="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="lmrp.Ca" valueReference="30" description="LMRP added-mass coefficient on its volume" causality="parameter" variability="fixed">
      <Real unit="1" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="lmrp.CdA_vertical" valueReference="31" description="LMRP vertical drag coefficient times area" causality="parameter" variability="fixed">
      <Real unit="m2" start="6.0"/>
    </ScalarVariable>
    <ScalarVariable name="lmrp.CdA_lateral" valueReference="32" description="LMRP lateral drag coefficient times area" causality="parameter" variability="fixed">
      <Real unit="m2" start="6.0"/>
    </ScalarVariable>
    <ScalarVariable name="bop.stiffness" valueReference="33" description="Stiffness of the LMRP-BOP contact after the release" causality="parameter" variability="fixed">
      <Real unit="N/m" start="100000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="bop.restitution" valueReference="34" description="Coefficient of restitution of the LMRP (with added mass) on the BOP contact, in [0.14, 1]" causality="parameter" variability="fixed">
      <Real unit="1" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="ufj.stiffness" valueReference="35" description="Upper flex joint rotational stiffness" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="572957.7951308233"/>
    </ScalarVariable>
    <ScalarVariable name="lfj.stiffness" valueReference="36" description="Lower flex joint rotational stiffness" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="572957.7951308233"/>
    </ScalarVariable>
    <ScalarVariable name="spar.diameter" valueReference="37" description="Spar hull diameter" causality="parameter" variability="fixed">
      <Real unit="m" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="spar.draft" valueReference="38" description="Spar draft" causality="parameter" variability="fixed">
      <Real unit="m" start="12.0"/>
    </ScalarVariable>
    <ScalarVariable name="spar.freeboard" valueReference="39" description="Spar freeboard" causality="parameter" variability="fixed">
      <Real unit="m" start="11.0"/>
    </ScalarVariable>
    <ScalarVariable name="spar.zG" valueReference="40" description="Height of the spar&apos;s centre of gravity" causality="parameter" variability="fixed">
      <Real unit="m" start="-10.0"/>
    </ScalarVariable>
    <ScalarVariable name="spar.kyy" valueReference="41" description="Pitch radius of gyration about the centre of gravity" causality="parameter" variability="fixed">
      <Real unit="m" start="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="spar.Cd" valueReference="42" description="Hull drag coefficient (Morison strips)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="spar.Ca" valueReference="43" description="Hull added-mass coefficient (Morison strips)" causality="parameter" variability="fixed">
      <Real unit="1" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="spar.Ca_end" valueReference="44" description="Keel added-mass coefficient (heave)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="spar.Cd_end" valueReference="45" description="Keel drag coefficient (heave)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="spar.heave_damping" valueReference="46" description="Additional linear heave damping, fraction of critical (radiation and viscous damping strip theory leaves out)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="mooring.anchor_radius" valueReference="47" description="Horizontal distance of the anchors from the spar axis" causality="parameter" variability="fixed">
      <Real unit="m" start="400.0"/>
    </ScalarVariable>
    <ScalarVariable name="mooring.fairlead_radius" valueReference="48" description="Fairlead radius in the body frame" causality="parameter" variability="fixed">
      <Real unit="m" start="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="mooring.fairlead_z" valueReference="49" description="Fairlead height in the body frame" causality="parameter" variability="fixed">
      <Real unit="m" start="-8.0"/>
    </ScalarVariable>
    <ScalarVariable name="mooring.length" valueReference="50" description="Unstretched length of each mooring line" causality="parameter" variability="fixed">
      <Real unit="m" start="440.0"/>
    </ScalarVariable>
    <ScalarVariable name="mooring.mass_per_length" valueReference="51" description="Mooring chain mass per length in air" causality="parameter" variability="fixed">
      <Real unit="kg/m" start="115.0"/>
    </ScalarVariable>
    <ScalarVariable name="mooring.steel_density" valueReference="52" description="Mooring chain steel density (for its submerged weight)" causality="parameter" variability="fixed">
      <Real unit="kg/m3" start="7850.0"/>
    </ScalarVariable>
    <ScalarVariable name="mooring.EA" valueReference="53" description="Axial stiffness of each mooring line" causality="parameter" variability="fixed">
      <Real unit="N" start="500000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="mooring.azimuth0" valueReference="54" description="Azimuth of the first mooring line (the others follow at equal spacing)" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.z_attachment" valueReference="55" description="Height of the cylinder&apos;s drill-floor attachment in the body frame" causality="parameter" variability="fixed">
      <Real unit="m" start="10.5"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.closed_length" valueReference="56" description="Attachment-to-ring distance with the cylinder fully retracted and the rod at the static tension (z_attachment - z_top - y0)" causality="parameter" variability="fixed">
      <Real unit="m" start="4.0"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.stroke" valueReference="57" description="Cylinder stroke S (shared with the tensioner)" causality="parameter" variability="fixed">
      <Real unit="m" start="3.0"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.y0" valueReference="58" description="Start stroke y0 (shared with the tensioner)" causality="parameter" variability="fixed">
      <Real unit="m" start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="winch.EA" valueReference="59" description="Axial stiffness EA of the winch wire standing in for the cylinder" causality="parameter" variability="fixed">
      <Real unit="N" start="100000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="winch.damping" valueReference="60" description="Axial damping of the winch wire" causality="parameter" variability="fixed">
      <Real unit="N.s/m" start="20000.0"/>
    </ScalarVariable>
    <ScalarVariable name="winch.tension_start" valueReference="61" description="Static wire tension at the start (link it to tensioner.cylinder.force_start)" causality="parameter" variability="fixed">
      <Real unit="N" start="374000.0"/>
    </ScalarVariable>
    <ScalarVariable name="endstop.k" valueReference="62" description="Stiffness of the ring-cylinder contact at the cap-end limit (it engages only with a slack rod; a taut rod reaches the limit through the tensioner piston stop)" causality="parameter" variability="fixed">
      <Real unit="N/m" start="1000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="endstop.d" valueReference="63" description="Damping of the ring-cylinder contact at the cap-end limit" causality="parameter" variability="fixed">
      <Real unit="N.s/m" start="1000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="guide.stiffness" valueReference="64" description="Lateral stiffness keeping the tension ring on the platform axis" causality="parameter" variability="fixed">
      <Real unit="N/m" start="100000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="guide.damping" valueReference="65" description="Lateral damping of the ring guide" causality="parameter" variability="fixed">
      <Real unit="N.s/m" start="30000.0"/>
    </ScalarVariable>
    <ScalarVariable name="disconnect.time" valueReference="66" description="Time of the LMRP disconnect (or the disconnect input, whichever first)" causality="parameter" variability="fixed">
      <Real unit="s" start="28.0"/>
    </ScalarVariable>
    <ScalarVariable name="solver.dt_internal" valueReference="67" description="Internal integration step; 0 = automatic from the stability bound" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="solver.fluid_dt" valueReference="68" description="Sampling interval of wave kinematics and mooring solution" causality="parameter" variability="fixed">
      <Real unit="s" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="winch.payout_rate" valueReference="69" description="Winch payout rate (connect tensioner.piston.velocity)" causality="input">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="winch.payout" valueReference="70" description="Payout since start for drift-free mode (connect tensioner.piston.payout)" causality="input">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="winch.force" valueReference="71" description="Wire force applied between attachment and ring (kinematic-kinetic mode, connect tensioner.rod.force_out)" causality="input">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="winch.tension" valueReference="72" description="Wire tension (connect to tensioner.rod.force)" causality="output">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="winch.accel" valueReference="73" description="Rod-end extension acceleration along the wire" causality="output">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="winch.velocity" valueReference="74" description="Rod-end extension velocity along the wire (kinematic-kinetic mode output)" causality="output">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="winch.payout_used" valueReference="75" description="Payout the wire has used since the start" causality="output">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="platform.surge" valueReference="76" description="Platform surge" causality="output">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="platform.heave" valueReference="77" description="Platform heave" causality="output">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="platform.pitch" valueReference="78" description="Platform pitch" causality="output">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="platform.accel_z" valueReference="79" description="Vertical acceleration of the platform at the cylinder attachment" causality="output">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="riser.top_tension" valueReference="80" description="Effective tension in the top riser segment (negative in compression)" causality="output">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="endstop.force" valueReference="81" description="Ring-cylinder contact force at the cap-end limit (non-zero only with a slack rod)" causality="output">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="lmrp.x" valueReference="82" description="LMRP (bottom node) horizontal position" causality="output">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="lmrp.z" valueReference="83" description="LMRP (bottom node, LFJ) height" causality="output">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="lmrp.vz" valueReference="84" description="LMRP vertical velocity" causality="output">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="lmrp.clearance" valueReference="85" description="LMRP bottom above the BOP top" causality="output">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="bop.contact_force" valueReference="86" description="LMRP-BOP contact force after the release (pushing the LMRP up)" causality="output">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="bop.impact_speed_max" valueReference="87" description="Closing speed of the fastest LMRP impact on the BOP so far" causality="output">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="bop.impact_speed_last" valueReference="88" description="Closing speed of the latest LMRP impact on the BOP" causality="output">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="mud.level" valueReference="89" description="Level of the riser&apos;s contents above MWL" causality="output">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="mud.drained_volume" valueReference="90" description="Volume of contents drained through the LMRP since the release" causality="output">
      <Real unit="m3"/>
    </ScalarVariable>
    <ScalarVariable name="mud.flow_rate" valueReference="91" description="Flow rate of contents out of the LMRP (negative: flowing back in)" causality="output">
      <Real unit="m3/s"/>
    </ScalarVariable>
    <ScalarVariable name="connector.force" valueReference="92" description="LMRP connector force while latched (0 after the disconnect)" causality="output">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="ufj.angle" valueReference="93" description="Upper flex joint angle" causality="output">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="lfj.angle" valueReference="94" description="Lower flex joint angle" causality="output">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="wave.elevation" valueReference="95" description="Wave elevation at the platform" causality="output">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="platform.hull_mass" valueReference="96" description="Hull mass from ballasting at the given draft in the static state" causality="calculatedParameter" variability="fixed">
      <Real unit="kg"/>
    </ScalarVariable>
    <ScalarVariable name="riser.stack_mass" valueReference="97" description="Mass of the disconnected stack (riser steel + LMRP)" causality="calculatedParameter" variability="fixed">
      <Real unit="kg"/>
    </ScalarVariable>
    <ScalarVariable name="riser.stack_submerged_weight" valueReference="98" description="Submerged weight of the disconnected stack" causality="calculatedParameter" variability="fixed">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="riser.axial_period" valueReference="99" description="Period of the first axial mode of the hung-off stack (platform heave, wire, riser and LMRP)" causality="calculatedParameter" variability="fixed">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="solver.dt_used" valueReference="100" description="Internal integration step in use" causality="calculatedParameter" variability="fixed">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="waves.kind" valueReference="0" description="Sea state: 0 = calm, 1 = regular Airy waves, 2 = irregular JONSWAP" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="waves.seed" valueReference="1" description="JONSWAP random phase seed" causality="parameter" variability="fixed">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="waves.n_components" valueReference="2" description="JONSWAP component count" causality="parameter" variability="fixed">
      <Integer start="100"/>
    </ScalarVariable>
    <ScalarVariable name="riser.n_segments" valueReference="3" description="Number of riser segments" causality="parameter" variability="fixed">
      <Integer start="30"/>
    </ScalarVariable>
    <ScalarVariable name="spar.strips" valueReference="4" description="Number of Morison strips along the hull" causality="parameter" variability="fixed">
      <Integer start="12"/>
    </ScalarVariable>
    <ScalarVariable name="mooring.n_lines" valueReference="5" description="Number of mooring lines" causality="parameter" variability="fixed">
      <Integer start="3"/>
    </ScalarVariable>
    <ScalarVariable name="coupling.mode" valueReference="6" description="Exchange direction: 0 = payout rate in, tension out (kinetic-kinematic); 1 = wire force in, rod velocity out (kinematic-kinetic)" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="disconnect.phase" valueReference="7" description="When to release after disconnect.time: 0 = at disconnect.time, 1 = at the next heave crest, 2 = trough, 3 = mid-rise, 4 = mid-fall (of the platform heave)" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="winch.payout_mode" valueReference="8" description="0 = integrate the payout rate; 1 = drift-free: payout input plus rate times the time since the communication point" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="bop.impacts" valueReference="9" description="Number of LMRP impacts on the BOP after the release" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="endstop.contacts" valueReference="10" description="Number of cap-end limit episodes so far (piston on its cap-end stop, or the ring on the closed cylinder)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="disconnect" valueReference="0" description="Release the LMRP when this becomes true (besides disconnect.time)" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="disconnected" valueReference="1" description="True once the LMRP has been released (connect to tensioner.arv.trigger)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="73" dependencies="" dependenciesKind=""/>
      <Unknown index="74" dependencies="" dependenciesKind=""/>
      <Unknown index="75" dependencies="" dependenciesKind=""/>
      <Unknown index="76" dependencies="" dependenciesKind=""/>
      <Unknown index="77" dependencies="" dependenciesKind=""/>
      <Unknown index="78" dependencies="" dependenciesKind=""/>
      <Unknown index="79" dependencies="" dependenciesKind=""/>
      <Unknown index="80" dependencies="" dependenciesKind=""/>
      <Unknown index="81" dependencies="" dependenciesKind=""/>
      <Unknown index="82" dependencies="" dependenciesKind=""/>
      <Unknown index="83" dependencies="" dependenciesKind=""/>
      <Unknown index="84" dependencies="" dependenciesKind=""/>
      <Unknown index="85" dependencies="" dependenciesKind=""/>
      <Unknown index="86" dependencies="" dependenciesKind=""/>
      <Unknown index="87" dependencies="" dependenciesKind=""/>
      <Unknown index="88" dependencies="" dependenciesKind=""/>
      <Unknown index="89" dependencies="" dependenciesKind=""/>
      <Unknown index="90" dependencies="" dependenciesKind=""/>
      <Unknown index="91" dependencies="" dependenciesKind=""/>
      <Unknown index="92" dependencies="" dependenciesKind=""/>
      <Unknown index="93" dependencies="" dependenciesKind=""/>
      <Unknown index="94" dependencies="" dependenciesKind=""/>
      <Unknown index="95" dependencies="" dependenciesKind=""/>
      <Unknown index="96" dependencies="" dependenciesKind=""/>
      <Unknown index="111" dependencies="" dependenciesKind=""/>
      <Unknown index="112" dependencies="" dependenciesKind=""/>
      <Unknown index="114" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="73" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="74" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="75" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="76" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="77" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="78" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="79" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="80" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="81" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="82" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="83" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="84" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="85" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="86" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="87" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="88" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="89" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="90" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="91" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="92" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="93" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="94" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="95" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="96" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="97" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="98" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="99" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="100" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="101" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="111" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="112" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="114" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 102 103 104 105 106 107 108 109 110" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
