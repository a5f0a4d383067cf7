# The hardware-abstraction layer. Flight side (codec, link interface, target
# links) builds into gpsatt_hal, flight code; host drivers and the encoder
# build into gpsatt_hal_host, host code only.
