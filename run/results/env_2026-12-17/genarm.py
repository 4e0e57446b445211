# generate an articulated-arm gripper.xml variant into /tmp/armexp/models/common/
# L3 = 0 (default): shoulder yaw + pitch, elbow, wrist ball; L3 > 0: a wrist-pitch link of that
# length between the forearm and the ball
import sys, math, re, json
P = dict(L3=0.0, m3=0.5, wlim=1.0, sx=0.0, sy=0.0, sz=0.7, L1=0.49, L2=0.49, d=0.2, m1=4.0, m2=2.5, damp=10.0, wdamp=10.0,
         arm=0.001, hx=0.0, hy=0.6, hz=0.2, hmass=0.132, hinertia=0.005)
for a in sys.argv[1:]:
    k, v = a.split('='); P[k] = float(v)
S = (P['sx'], P['sy'], P['sz']); B = (P['hx'], P['hy'], P['hz'] + P['d']); W = (B[0], B[1], B[2] + P['L3'])
dv = [W[i]-S[i] for i in range(3)]; D = math.sqrt(sum(x*x for x in dv))
L1, L2 = P['L1'], P['L2']
# elbow in the plane through S, W and world z, bent upward
a = (L1*L1 - L2*L2 + D*D) / (2*D); h = math.sqrt(max(L1*L1 - a*a, 1e-9))
u = [x/D for x in dv]
# up-perpendicular: component of z orthogonal to u
z = [0,0,1]; dot = sum(z[i]*u[i] for i in range(3)); p = [z[i]-dot*u[i] for i in range(3)]
pn = math.sqrt(sum(x*x for x in p)); p = [x/pn for x in p]
E = [S[i] + a*u[i] + h*p[i] for i in range(3)]
# elbow hinge axis: perpendicular to the arm plane
ax = [u[1]*p[2]-u[2]*p[1], u[2]*p[0]-u[0]*p[2], u[0]*p[1]-u[1]*p[0]]
u1=[(E[i]-S[i])/L1 for i in range(3)]; u2=[(W[i]-E[i])/L2 for i in range(3)]
phi=math.acos(max(-1,min(1,sum(u1[i]*u2[i] for i in range(3)))))
f = lambda v: ' '.join('%.6g' % x for x in v)
rel = lambda A, B: [B[i]-A[i] for i in range(3)]
src = open('/work/main/models/common/gripper.xml').read()
# replace the hand's free joint by the arm chain
start = src.index('  <!-- the centre of the arm')
hand_open = src.index('  <body name="hand"')
end_hand = src.rindex('  </body>')
hand_block = src[hand_open:end_hand+len('  </body>')]
hand_block = re.sub(r'<joint name="hand_free"[^>]*/>',
    '<joint name="arm_wrist" type="ball" pos="%g 0 0" damping="%g" armature="%g"/>' % (-P['d'], P['wdamp'], P['arm']), hand_block)
hand_block = hand_block.replace('<body name="hand" pos="0 0.6 0.2"', '<body name="hand" pos="%s"' % f(rel(B,(P['hx'],P['hy'],P['hz']))))
hand_block = re.sub(r'mass="0.132" diaginertia="0.005 0.005 0.005"', 'mass="%g" diaginertia="%g %g %g"' % (P['hmass'], P['hinertia'],P['hinertia'],P['hinertia']), hand_block)
arm = f'''  <body name="arm_upper" pos="{f(S)}">
    <joint name="arm_yaw" type="hinge" axis="0 0 1" damping="{P['damp']}" armature="{P['arm']}"/>
    <joint name="arm_pitch" type="hinge" axis="{f(ax)}" damping="{P['damp']}" armature="{P['arm']}"/>
    <geom name="arm_upper_geom" type="capsule" fromto="0 0 0 {f(rel(S,E))}" size="0.04" mass="{P['m1']}" contype="0" conaffinity="0" group="5"/>
    <body name="arm_fore" pos="{f(rel(S,E))}">
      <joint name="arm_elbow" type="hinge" axis="{f(ax)}" limited="true" range="{-(math.pi-phi-0.3):.4f} {phi-P.get('straight',0.01):.4f}" damping="{P['damp']}" armature="{P['arm']}"/>
      <geom name="arm_fore_geom" type="capsule" fromto="0 0 0 {f(rel(E,W))}" size="0.035" mass="{P['m2']}" contype="0" conaffinity="0" group="5"/>
      <body name="arm_wrist_frame" pos="{f(rel(E,W))}">
'''
if P['L3'] > 0:
    arm += f'''        <joint name="arm_wrist_pitch" type="hinge" axis="{f(ax)}" limited="true" range="{-P['wlim']:.4f} {P['wlim']:.4f}" damping="{P['damp']}" armature="{P['arm']}"/>
        <geom name="arm_wrist_geom" type="capsule" fromto="0 0 0 0 0 {-P['L3']:.6g}" size="0.03" mass="{P['m3']}" contype="0" conaffinity="0" group="5"/>
        <body name="arm_ball_frame" pos="0 0 {-P['L3']:.6g}">
'''
hand_block = '\n'.join('      ' + l if l.strip() else l for l in hand_block.split('\n'))
close = '        </body>\n' if P['L3'] > 0 else ''
out = src[:start] + arm + hand_block + '\n' + close + '      </body>\n    </body>\n  </body>\n</mujoco>\n'
open('/tmp/armexp/models/common/gripper.xml', 'w').write(out)
ctl = open('/work/main/models/common/gripper_control.xml').read()
if P.get('wf', 0) <= 0:
    ctl = re.sub(r'<general name="arm_weight"[^>]*/>', '', ctl, flags=re.S)
else:
    ctl = ctl.replace('biasprm="32.6 0 0"', 'biasprm="%g 0 0"' % P['wf'])
ctl = re.sub(r'<tendon>.*?</tendon>', '', ctl, flags=re.S)
open('/tmp/armexp/models/common/gripper_control.xml', 'w').write(ctl)
print('elbow', [round(x,3) for x in E], 'D', round(D,3))
