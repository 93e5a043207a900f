<?xml version="1.0"?>
<!-- Fig. 7.2: acquisition of one feedback signal (SPEC 4.10): the encoder counts the shaft
     angle, the count becomes the joint angle through the resolution, the gear ratio and the
     calibration offset, a low-pass filter smooths it and a backward difference gives its rate.
     Resolution, offset, filter and derivative method are not given in the dissertation (ER-30);
     defaults are SPEC proposal P-6 (first-order low-pass, 20 ms; backward difference; 1 ms
     sampling) with a 2000-count encoder behind a 1:10 belt. The filter starts at the first
     sample it sees (y0 = input), not at 0. -->
<diagram figure="7.2" title="Feedback signal acquisition (one channel)">
  <param name="counts_per_rev" value="2000"/>   <!-- encoder resolution [counts/rev] -->
  <param name="ratio" value="10"/>              <!-- encoder turns per joint turn (1:10 belt) -->
  <param name="offset" value="0"/>              <!-- calibration offset [rad] -->
  <param name="tau" value="0.02"/>              <!-- low-pass time constant [s], P-6 -->
  <param name="period" value="0.001"/>          <!-- I/O sample time [s] -->
  <inport name="angle"/>                        <!-- true joint angle [rad] -->
  <block id="enc" type="Encoder" counts_per_rev="counts_per_rev" ratio="ratio" period="period"/>
  <block id="to_rad" type="EncoderToAngle" counts_per_rev="counts_per_rev" ratio="ratio"
         offset="offset"/>
  <block id="lowpass" type="FirstOrder" tau="tau" period="period" y0="input"/>
  <block id="rate" type="BackwardDifference" period="period"/>
  <connect from="angle" to="enc.angle"/>
  <connect from="enc.counts" to="to_rad.counts"/>
  <connect from="to_rad.angle" to="lowpass.in"/>
  <connect from="lowpass.out" to="rate.in"/>
  <outport name="raw" from="to_rad.angle"/>
  <outport name="angle_f" from="lowpass.out"/>
  <outport name="rate" from="rate.out"/>
</diagram>
