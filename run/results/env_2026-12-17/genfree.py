# generate a variant of the calibrated free hand (models/common/gripper*.xml) into /tmp/armexp:
# the reach tendons' centre, stop and damper, the hand's damping, mass and the arm's weight
import sys, re
P = dict(shy=0.0, shz=0.33, stop=0.83, stop_tc=0.02, dmp_r=0.71, dmp=300.0, hdamp=40.0,
         hmass=0.132, weight=32.6, rinertia=0.005)
for a in sys.argv[1:]:
    k, v = a.split('='); P[k] = float(v)
g = open('/work/main/models/common/gripper.xml').read()
g = g.replace('<site name="armShoulder" pos="0 0 0.33"', '<site name="armShoulder" pos="0 %g %g"' % (P['shy'], P['shz']))
g = g.replace('<joint name="hand_free" type="free" damping="40"/>', '<joint name="hand_free" type="free" damping="%g"/>' % P['hdamp'])
r = P['rinertia']
g = g.replace('mass="0.132" diaginertia="0.005 0.005 0.005"', 'mass="%g" diaginertia="%g %g %g"' % (P['hmass'], r, r, r))
c = open('/work/main/models/common/gripper_control.xml').read()
c = c.replace('biasprm="32.6 0 0"', 'biasprm="%g 0 0"' % P['weight'])
c = c.replace('<spatial name="arm_reach" limited="true" range="0 0.83">',
              '<spatial name="arm_reach" limited="true" range="0 %g" solreflimit="%g 1">' % (P['stop'], P['stop_tc']))
c = c.replace('<spatial name="arm_reach_damper" limited="true" range="0 0.71" solreflimit="-0 -300">',
              '<spatial name="arm_reach_damper" limited="true" range="0 %g" solreflimit="-0 -%g">' % (P['dmp_r'], P['dmp']))
for s, n in ((g, 'gripper.xml'), (c, 'gripper_control.xml')):
    open('/tmp/armexp/models/common/' + n, 'w').write(s)
