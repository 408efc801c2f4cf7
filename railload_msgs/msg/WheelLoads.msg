# The loads of the four rail wheels A, B, C, D of one sample together (topic wheel/loads,
# published by wheel_load_node beside the per-wheel WrenchStamped topics wheel/<x>/load;
# docs/interfaces.md).  NaN everywhere while the load is unknown (known false).

# stamp: the input sample's stamp; frame_id: the track frame (track_center with the
# node's frame_prefix), whose axes every wheel frame wheel_<x> shares.
std_msgs/Header header

bool known                           # the load is known (valid, primed, finite input)
geometry_msgs/Vector3[4] force       # force each wheel exerts on its rail from the total
                                     # load [N]: (fx, fy, -Q), as wheel/<x>/load
geometry_msgs/Vector3[4] static_force  # the same from the static load, as
                                     # wheel/<x>/static_load
float64[4] q                         # vertical wheel load Q [N] (paper eq. 13-14)
float64[4] y_over_q                  # |Y|/Q [-]: +inf for a flange force on an unloaded wheel
float64[4] unloading                 # unloading dQ/Q = (Q_static - Q)/Q_static [-]
float64 stability_margin             # centre of pressure to the edge of the support
                                     # rectangle [m] (negative: tipping)
