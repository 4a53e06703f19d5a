"""Unit conversions to SI: the config speaks bar, um and kHz (a leaf module, imported by every layer)."""

BAR_PA = 1.0e5
UM_M = 1.0e-6
KHZ_HZ = 1.0e3
