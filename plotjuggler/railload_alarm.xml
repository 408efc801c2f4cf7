<?xml version='1.0' encoding='UTF-8'?>
<!-- PlotJuggler layout of railload_ros: the lift-off alarm's state (alarm/state,
     railload_msgs/AlarmState) and the four wheel loads of each sample (wheel/loads,
     railload_msgs/WheelLoads), in the root namespace; wheel order A, B, C, D ([0]..[3]).
     Live: ros2 run plotjuggler plotjuggler -l <this file> (ROS2 Topic Subscriber);
     a bag of `railload record`: load it with the same layout.  Header stamps on the time
     axis.  docs/interfaces.md: the fields. -->
<root>
 <tabbed_widget name="Main Window" parent="main_window">
  <Tab tab_name="railload alarm" containers="1">
   <Container>
    <DockSplitter orientation="-" count="4" sizes="0.25;0.25;0.25;0.25">
    <DockArea name="wheel loads Q [N]">
     <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
      <range left="0" right="1" bottom="0" top="1"/>
      <limitY/>
       <curve name="/wheel/loads/q[0]" color="#1f77b4"/>
       <curve name="/wheel/loads/q[1]" color="#d62728"/>
       <curve name="/wheel/loads/q[2]" color="#2ca02c"/>
       <curve name="/wheel/loads/q[3]" color="#ff7f0e"/>
       <curve name="/alarm/state/min_q" color="#9467bd"/>
     </plot>
    </DockArea>
    <DockArea name="utilisation of the unloading limit [-]">
     <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
      <range left="0" right="1" bottom="0" top="1"/>
      <limitY/>
       <curve name="/alarm/state/utilisation" color="#1f77b4"/>
       <curve name="/alarm/state/wheel_utilisation[0]" color="#d62728"/>
       <curve name="/alarm/state/wheel_utilisation[1]" color="#2ca02c"/>
       <curve name="/alarm/state/wheel_utilisation[2]" color="#ff7f0e"/>
       <curve name="/alarm/state/wheel_utilisation[3]" color="#9467bd"/>
     </plot>
    </DockArea>
    <DockArea name="stability margin [m], time to lift-off [s]">
     <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
      <range left="0" right="1" bottom="0" top="1"/>
      <limitY/>
       <curve name="/alarm/state/stability_margin" color="#1f77b4"/>
       <curve name="/alarm/state/time_to_lift_off" color="#d62728"/>
     </plot>
    </DockArea>
    <DockArea name="alarm: lift_off, reason, forecast">
     <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
      <range left="0" right="1" bottom="0" top="1"/>
      <limitY/>
       <curve name="/alarm/state/lift_off" color="#1f77b4"/>
       <curve name="/alarm/state/reason" color="#d62728"/>
       <curve name="/alarm/state/lift_off_forecast" color="#2ca02c"/>
     </plot>
    </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
  <currentTabIndex index="0"/>
 </tabbed_widget>
 <use_relative_time_offset enabled="1"/>
 <Plugins>
  <plugin ID="ROS2 Topic Subscriber">
   <use_header_stamp value="true"/>
   <discard_large_arrays value="true"/>
   <max_array_size value="100"/>
   <boolean_strings_to_number value="true"/>
   <remove_suffix_from_strings value="true"/>
   <selected_topics value="/alarm/state;/wheel/loads"/>
  </plugin>
  <plugin ID="DataLoad ROS2 bags">
   <use_header_stamp value="true"/>
   <discard_large_arrays value="true"/>
   <max_array_size value="100"/>
   <boolean_strings_to_number value="true"/>
   <remove_suffix_from_strings value="true"/>
   <selected_topics value="/alarm/state;/wheel/loads"/>
  </plugin>
 </Plugins>
 <previouslyLoaded_Datafiles/>
 <customMathEquations/>
 <snippets/>
</root>
