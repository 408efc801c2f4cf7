# The numbers behind railload_ros' fail-safe lift-off alarm, one message a sample
# (topic alarm/state, published by wheel_load_node; docs/interfaces.md).
# NaN wherever the load is unknown (reason REASON_LOAD_UNKNOWN or REASON_NO_INPUT).

# reason: why the alarm is in its state, ordered by severity; every code above
# REASON_RECOVERING raises the alarm at once (railload_ros.core.alarm.Reason).
uint8 REASON_CLEAR=0          # every wheel above alarm.min_wheel_load, alarm clear
uint8 REASON_RECOVERING=1     # above the limit again, waiting for alarm.clear_delay
uint8 REASON_LIFT_OFF=2       # a wheel at or below alarm.min_wheel_load
uint8 REASON_TIPPING=3        # centre of pressure outside the support rectangle
uint8 REASON_LOAD_UNKNOWN=4   # invalid input or a rate filter not yet primed
uint8 REASON_NO_INPUT=5       # no input for ingest.input_timeout (the watchdog)

# wheel_at_risk: the least loaded wheel (order of the wheel/<x>/load topics).
int8 WHEEL_UNKNOWN=-1
int8 WHEEL_A=0                # wheel_a, rear left (docs/interfaces.md: the frames)
int8 WHEEL_B=1                # wheel_b, rear right
int8 WHEEL_C=2                # wheel_c, front left
int8 WHEEL_D=3                # wheel_d, front right

# stamp: the input sample's stamp (the watchdog's message repeats the last one);
# frame_id: the track frame (track_center with the node's frame_prefix).
std_msgs/Header header

uint8 reason
bool lift_off                 # the alarm after this sample (true: raised, motion not safe)
int8 wheel_at_risk
float64 min_q                 # vertical load Q of the wheel at risk [N]
float64 stability_margin      # centre of pressure to the edge of the support rectangle [m]
float64 utilisation           # share of the unloading limit in use, the most unloaded wheel
                              # [-]: 0 at rest or heavier, 1 at the alarm limit
float64[4] wheel_utilisation  # the same per wheel, A, B, C, D [-]
float64 time_to_lift_off      # forecast [s] from the trend of the margins: +inf beyond
                              # alarm.forecast_horizon, NaN while unknown
bool lift_off_forecast        # a lift-off forecast within alarm.forecast_horizon
