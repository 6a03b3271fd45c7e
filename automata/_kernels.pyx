# cython: language_level=3, binding=True, annotation_typing=False, auto_pickle=False
"""Written by ``python -m tools.kernels --write`` from the shapes of the generated functions
(automata/kernels.py): do not edit."""

import math

from libc.math cimport atan2 as c_atan2, copysign, cos as c_cos, fmod, isnan
from libc.math cimport sin as c_sin, sqrt as c_sqrt

cdef object _hypot = math.hypot


cdef inline double _cos(double x) except? -2.0:
    cdef double r = c_cos(x)
    if isnan(r) and not isnan(x):
        raise ValueError("math domain error")
    return r


cdef inline double _sin(double x) except? -2.0:
    cdef double r = c_sin(x)
    if isnan(r) and not isnan(x):
        raise ValueError("math domain error")
    return r


cdef inline double _sqrt(double x) except? -2.0:
    cdef double r = c_sqrt(x)
    if isnan(r) and not isnan(x):
        raise ValueError("math domain error")
    return r


cdef inline double _atan2(double y, double x):
    return c_atan2(y, x)


cdef inline double _pypow(double x, double y) except? -1.0:
    """Python's float power, boxed: a C compiler turns ``pow(x, 2.0)`` into ``x * x``, which libm's
    ``pow`` (what Python calls) need not equal in the last bit."""
    cdef object base = x, exponent = y
    return base ** exponent


cdef inline double _pymod(double vx, double wx) except? -1.0:
    """Python's float remainder (the sign of the divisor, a zero remainder signed as the divisor)."""
    cdef double mod
    if wx == 0.0:
        raise ZeroDivisionError("float modulo")
    mod = fmod(vx, wx)
    if mod:
        if (wx < 0) != (mod < 0):
            mod += wx
    else:
        mod = copysign(0.0, wx)
    return mod


cdef class K00a041092b5b7585:
    """The kernel of ``field_velocity`` (shape 00a041092b5b7585)."""

    def __init__(self, constants, objects):
        pass

    def field_velocity(self, values):
        cdef double c, s, theta, v0, v1, vx, vy
        theta, vx, vy, w = (values[2], values[7], values[8], values[9])
        c, s = (_cos(theta), _sin(theta))
        v0, v1 = (c * vx - s * vy, s * vx + c * vy)
        return (v0, v1, w)


cdef class K0445dbaf6ec3c632:
    """The kernel of ``value_slopes`` (shape 0445dbaf6ec3c632)."""

    def __init__(self, constants, objects):
        pass

    def value_slopes(self, h, double s):
        cdef double c0, c1, c2, c3, c4, c5, d1, d2, k2, k3, k4, l3, l4, v
        c0, c1, c2, c3, c4, c5, k2, k3, k4, l3, l4, _ = h
        v = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
        d1 = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
        d2 = k2 + s * (l3 + s * (l4 + s * 20 * c5))
        return (v, d1, d2)


cdef class K05f4c5ecc406e139:
    """The kernel of ``first`` (shape 05f4c5ecc406e139)."""
    cdef double _k0
    cdef object _o0

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._o0 = objects[0]

    def first(self, v, labels):
        if self._o0 in labels and v['beta_spread'] <= self._k0:
            return 0
        return -1


cdef class K061701aa39a56e2e:
    """The kernel of ``guard`` (shape 061701aa39a56e2e)."""
    cdef double _k0, _k1, _k2, _k3, _k4

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]

    def guard(self, v):
        return (abs(v['beta1']) >= self._k0 or abs(v['beta2']) >= self._k1) and (abs(v['beta3']) >= self._k2 or abs(v['beta4']) >= self._k3) and (abs(v['heading_error']) >= self._k4)


cdef class K08ca4f53a56588ae:
    """The kernel of ``apply`` (shape 08ca4f53a56588ae)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7, _k8, _k9, _k10, _k11, _k12, _k13, _k14, _k15, _k16, _k17, _k18, _k19, _k20, _k21, _k22, _k23, _k24, _k25, _k26, _k27, _k28, _k29, _k30, _k31, _k32, _k33, _k34, _k35, _k36, _k37, _k38, _k39, _k40, _k41, _k42, _k43, _k44, _k45, _k46, _k47, _k48, _k49, _k50, _k51, _k52, _k53, _k54, _k55, _k56, _k57, _k58, _k59, _k60, _k61, _k62, _k63, _k64, _k65, _k66, _k67, _k68, _k69, _k70, _k71, _k72, _k73, _k74, _k75, _k76, _k77, _k78, _k79, _k80, _k81, _k82, _k83, _k84, _k85, _k86, _k87, _k88, _k89, _k90, _k91, _k92, _k93, _k94, _k95, _k96, _k97, _k98, _k99, _k100, _k101, _k102, _k103, _k104, _k105, _k106
    cdef object _o0, _o1, _o2, _o3, _o4, _o5, _o6, _o7, _o8, _o9, _o10

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._k8 = constants[8]
        self._k9 = constants[9]
        self._k10 = constants[10]
        self._k11 = constants[11]
        self._k12 = constants[12]
        self._k13 = constants[13]
        self._k14 = constants[14]
        self._k15 = constants[15]
        self._k16 = constants[16]
        self._k17 = constants[17]
        self._k18 = constants[18]
        self._k19 = constants[19]
        self._k20 = constants[20]
        self._k21 = constants[21]
        self._k22 = constants[22]
        self._k23 = constants[23]
        self._k24 = constants[24]
        self._k25 = constants[25]
        self._k26 = constants[26]
        self._k27 = constants[27]
        self._k28 = constants[28]
        self._k29 = constants[29]
        self._k30 = constants[30]
        self._k31 = constants[31]
        self._k32 = constants[32]
        self._k33 = constants[33]
        self._k34 = constants[34]
        self._k35 = constants[35]
        self._k36 = constants[36]
        self._k37 = constants[37]
        self._k38 = constants[38]
        self._k39 = constants[39]
        self._k40 = constants[40]
        self._k41 = constants[41]
        self._k42 = constants[42]
        self._k43 = constants[43]
        self._k44 = constants[44]
        self._k45 = constants[45]
        self._k46 = constants[46]
        self._k47 = constants[47]
        self._k48 = constants[48]
        self._k49 = constants[49]
        self._k50 = constants[50]
        self._k51 = constants[51]
        self._k52 = constants[52]
        self._k53 = constants[53]
        self._k54 = constants[54]
        self._k55 = constants[55]
        self._k56 = constants[56]
        self._k57 = constants[57]
        self._k58 = constants[58]
        self._k59 = constants[59]
        self._k60 = constants[60]
        self._k61 = constants[61]
        self._k62 = constants[62]
        self._k63 = constants[63]
        self._k64 = constants[64]
        self._k65 = constants[65]
        self._k66 = constants[66]
        self._k67 = constants[67]
        self._k68 = constants[68]
        self._k69 = constants[69]
        self._k70 = constants[70]
        self._k71 = constants[71]
        self._k72 = constants[72]
        self._k73 = constants[73]
        self._k74 = constants[74]
        self._k75 = constants[75]
        self._k76 = constants[76]
        self._k77 = constants[77]
        self._k78 = constants[78]
        self._k79 = constants[79]
        self._k80 = constants[80]
        self._k81 = constants[81]
        self._k82 = constants[82]
        self._k83 = constants[83]
        self._k84 = constants[84]
        self._k85 = constants[85]
        self._k86 = constants[86]
        self._k87 = constants[87]
        self._k88 = constants[88]
        self._k89 = constants[89]
        self._k90 = constants[90]
        self._k91 = constants[91]
        self._k92 = constants[92]
        self._k93 = constants[93]
        self._k94 = constants[94]
        self._k95 = constants[95]
        self._k96 = constants[96]
        self._k97 = constants[97]
        self._k98 = constants[98]
        self._k99 = constants[99]
        self._k100 = constants[100]
        self._k101 = constants[101]
        self._k102 = constants[102]
        self._k103 = constants[103]
        self._k104 = constants[104]
        self._k105 = constants[105]
        self._k106 = constants[106]
        self._o0 = objects[0]
        self._o1 = objects[1]
        self._o2 = objects[2]
        self._o3 = objects[3]
        self._o4 = objects[4]
        self._o5 = objects[5]
        self._o6 = objects[6]
        self._o7 = objects[7]
        self._o8 = objects[8]
        self._o9 = objects[9]
        self._o10 = objects[10]

    def apply(self, values, out, previous):
        cdef double along, angle, angle0, angle1, angle2, angle3, aw, ax, ay, b, change, last, nw, nx, ny, rate, rate0, rate1, rate2, rate3, sq, step, target, ux, uy, vx, vy, w
        vectors = out.__dict__
        follow = out.follow_twist
        wanted = limited = None
        twist_rate = vectors[self._o3]
        ax, ay, aw = twist_rate if twist_rate.__class__ is tuple else self._o4(twist_rate)
        vx, vy, w = (values[7], values[8], values[9])
        saturation = []
        sq = vx * vx + vy * vy + w * w
        along = ax * vx + ay * vy + aw * w
        nx, ny, nw = (vx + self._k104 * ax, vy + self._k104 * ay, w + self._k104 * aw)
        if sq > self._k0 and along > self._k1:
            if (_hypot(nx, ny) + abs(nw) * self._k105) * (self._k2 + self._k3) > self._k106:
                demanded = [self._o7(nx - nw * y, ny + nw * x) for x, y in self._o0]
                if max(demanded) > self._k106:
                    ax, ay, aw = (ax - along / sq * vx, ay - along / sq * vy, aw - along / sq * w)
                    nx, ny, nw = (vx + self._k104 * ax, vy + self._k104 * ay, w + self._k104 * aw)
                    saturation += [self._o2('wheel_speed', i, v, self._k106) for i, v in enumerate(demanded) if self._o5(v, self._k106)]
        ux, uy = (nx - nw * self._k4, ny + nw * self._k5)
        last = previous[0]
        if follow and ux * ux + uy * uy > self._k6:
            b = values[3]
            change = _pymod(_atan2(uy, ux) - b, self._k7)
            if change > self._k8:
                change -= self._k9
            rate = change / self._k10
            if rate > self._k11:
                demand, rate = (rate, self._k12)
            elif rate < self._k13:
                demand, rate = (-rate, self._k14)
            else:
                demand = None
            target = b + change
        else:
            if wanted is None:
                wanted = self._o4(vectors[self._o1])
            rate = wanted[0]
            if rate > self._k15:
                demand, rate = (rate, self._k16)
            elif rate < self._k17:
                demand, rate = (-rate, self._k18)
            else:
                demand = None
            target = last + rate * self._k19
        step = _pymod(target - last, self._k20)
        if step > self._k21:
            step -= self._k22
        if step > self._k23 or step < self._k24:
            angle = last + self._k25 if step > self._k26 else last - self._k27
            limited = (limited or []) + [(0, self._k28 if demand is None else demand, step)]
        else:
            angle = last + step
            if demand is not None:
                limited = (limited or []) + [(0, demand, step)]
        rate0, angle0 = (rate, angle)
        ux, uy = (nx - nw * self._k29, ny + nw * self._k30)
        last = previous[1]
        if follow and ux * ux + uy * uy > self._k31:
            b = values[4]
            change = _pymod(_atan2(uy, ux) - b, self._k32)
            if change > self._k33:
                change -= self._k34
            rate = change / self._k35
            if rate > self._k36:
                demand, rate = (rate, self._k37)
            elif rate < self._k38:
                demand, rate = (-rate, self._k39)
            else:
                demand = None
            target = b + change
        else:
            if wanted is None:
                wanted = self._o4(vectors[self._o1])
            rate = wanted[1]
            if rate > self._k40:
                demand, rate = (rate, self._k41)
            elif rate < self._k42:
                demand, rate = (-rate, self._k43)
            else:
                demand = None
            target = last + rate * self._k44
        step = _pymod(target - last, self._k45)
        if step > self._k46:
            step -= self._k47
        if step > self._k48 or step < self._k49:
            angle = last + self._k50 if step > self._k51 else last - self._k52
            limited = (limited or []) + [(1, self._k53 if demand is None else demand, step)]
        else:
            angle = last + step
            if demand is not None:
                limited = (limited or []) + [(1, demand, step)]
        rate1, angle1 = (rate, angle)
        ux, uy = (nx - nw * self._k54, ny + nw * self._k55)
        last = previous[2]
        if follow and ux * ux + uy * uy > self._k56:
            b = values[5]
            change = _pymod(_atan2(uy, ux) - b, self._k57)
            if change > self._k58:
                change -= self._k59
            rate = change / self._k60
            if rate > self._k61:
                demand, rate = (rate, self._k62)
            elif rate < self._k63:
                demand, rate = (-rate, self._k64)
            else:
                demand = None
            target = b + change
        else:
            if wanted is None:
                wanted = self._o4(vectors[self._o1])
            rate = wanted[2]
            if rate > self._k65:
                demand, rate = (rate, self._k66)
            elif rate < self._k67:
                demand, rate = (-rate, self._k68)
            else:
                demand = None
            target = last + rate * self._k69
        step = _pymod(target - last, self._k70)
        if step > self._k71:
            step -= self._k72
        if step > self._k73 or step < self._k74:
            angle = last + self._k75 if step > self._k76 else last - self._k77
            limited = (limited or []) + [(2, self._k78 if demand is None else demand, step)]
        else:
            angle = last + step
            if demand is not None:
                limited = (limited or []) + [(2, demand, step)]
        rate2, angle2 = (rate, angle)
        ux, uy = (nx - nw * self._k79, ny + nw * self._k80)
        last = previous[3]
        if follow and ux * ux + uy * uy > self._k81:
            b = values[6]
            change = _pymod(_atan2(uy, ux) - b, self._k82)
            if change > self._k83:
                change -= self._k84
            rate = change / self._k85
            if rate > self._k86:
                demand, rate = (rate, self._k87)
            elif rate < self._k88:
                demand, rate = (-rate, self._k89)
            else:
                demand = None
            target = b + change
        else:
            if wanted is None:
                wanted = self._o4(vectors[self._o1])
            rate = wanted[3]
            if rate > self._k90:
                demand, rate = (rate, self._k91)
            elif rate < self._k92:
                demand, rate = (-rate, self._k93)
            else:
                demand = None
            target = last + rate * self._k94
        step = _pymod(target - last, self._k95)
        if step > self._k96:
            step -= self._k97
        if step > self._k98 or step < self._k99:
            angle = last + self._k100 if step > self._k101 else last - self._k102
            limited = (limited or []) + [(3, self._k103 if demand is None else demand, step)]
        else:
            angle = last + step
            if demand is not None:
                limited = (limited or []) + [(3, demand, step)]
        rate3, angle3 = (rate, angle)
        rates, command = ([rate0, rate1, rate2, rate3], [angle0, angle1, angle2, angle3])
        if limited:
            saturation += self._o10(limited)
        torques = self._o6(values, out, rates, (ax, ay, aw), saturation)
        angles = command
        return (rates, command, angles, self._o8(self._o9, command, nx, ny, nw), (ax, ay, aw), torques, saturation)


cdef class K0bebf3734e9c143b:
    """The kernel of ``wrap_wheel_angles`` (shape 0bebf3734e9c143b)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7, _k8, _k9, _k10, _k11, _k12, _k13, _k14, _k15, _k16, _k17, _k18, _k19

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._k8 = constants[8]
        self._k9 = constants[9]
        self._k10 = constants[10]
        self._k11 = constants[11]
        self._k12 = constants[12]
        self._k13 = constants[13]
        self._k14 = constants[14]
        self._k15 = constants[15]
        self._k16 = constants[16]
        self._k17 = constants[17]
        self._k18 = constants[18]
        self._k19 = constants[19]

    def wrap_wheel_angles(self, values):
        cdef double b
        b = _pymod(values[3] + self._k0, self._k1) - self._k2
        values[3] = self._k3 if b == self._k4 else b
        b = _pymod(values[4] + self._k5, self._k6) - self._k7
        values[4] = self._k8 if b == self._k9 else b
        b = _pymod(values[5] + self._k10, self._k11) - self._k12
        values[5] = self._k13 if b == self._k14 else b
        b = _pymod(values[6] + self._k15, self._k16) - self._k17
        values[6] = self._k18 if b == self._k19 else b
        return values


cdef class K0f4472735bc62195:
    """The kernel of ``first`` (shape 0f4472735bc62195)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7
    cdef object _o0

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._o0 = objects[0]

    def first(self, v, labels):
        if self._o0 in labels:
            return 0
        t0 = abs(v['beta1']) >= self._k0 or abs(v['beta2']) >= self._k1
        if t0 and abs(v['beta3']) < self._k2 and (abs(v['beta4']) < self._k3):
            return 1
        if t0 and abs(v['heading_error']) < self._k4:
            return 2
        if t0 and (abs(v['beta3']) >= self._k5 or abs(v['beta4']) >= self._k6) and (abs(v['heading_error']) >= self._k7):
            return 3
        return -1


cdef class K190dfedcda0b5213:
    """The kernel of ``hold`` (shape 190dfedcda0b5213)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7, _k8, _k9, _k10, _k11, _k12, _k13, _k14, _k15, _k16, _k17, _k18, _k19, _k20, _k21, _k22, _k23, _k24, _k25, _k26, _k27, _k28, _k29, _k30, _k31, _k32, _k33, _k34, _k35, _k36, _k37, _k38, _k39, _k40, _k41, _k42, _k43, _k44, _k45, _k46, _k47, _k48, _k49, _k50, _k51, _k52, _k53, _k54, _k55, _k56, _k57, _k58, _k59, _k60, _k61, _k62, _k63, _k64, _k65, _k66, _k67, _k68, _k69, _k70, _k71, _k72, _k73, _k74, _k75, _k76, _k77, _k78, _k79, _k80, _k81, _k82, _k83, _k84, _k85, _k86, _k87, _k88, _k89, _k90, _k91, _k92, _k93, _k94, _k95, _k96, _k97, _k98, _k99, _k100, _k101, _k102, _k103, _k104, _k105, _k106, _k107, _k108, _k109, _k110, _k111, _k112, _k113, _k114, _k115, _k116, _k117, _k118, _k119, _k120, _k121, _k122, _k123, _k124, _k125, _k126, _k127, _k128, _k129, _k130, _k131, _k132, _k133, _k134, _k135, _k136, _k137, _k138, _k139, _k140, _k141, _k142

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._k8 = constants[8]
        self._k9 = constants[9]
        self._k10 = constants[10]
        self._k11 = constants[11]
        self._k12 = constants[12]
        self._k13 = constants[13]
        self._k14 = constants[14]
        self._k15 = constants[15]
        self._k16 = constants[16]
        self._k17 = constants[17]
        self._k18 = constants[18]
        self._k19 = constants[19]
        self._k20 = constants[20]
        self._k21 = constants[21]
        self._k22 = constants[22]
        self._k23 = constants[23]
        self._k24 = constants[24]
        self._k25 = constants[25]
        self._k26 = constants[26]
        self._k27 = constants[27]
        self._k28 = constants[28]
        self._k29 = constants[29]
        self._k30 = constants[30]
        self._k31 = constants[31]
        self._k32 = constants[32]
        self._k33 = constants[33]
        self._k34 = constants[34]
        self._k35 = constants[35]
        self._k36 = constants[36]
        self._k37 = constants[37]
        self._k38 = constants[38]
        self._k39 = constants[39]
        self._k40 = constants[40]
        self._k41 = constants[41]
        self._k42 = constants[42]
        self._k43 = constants[43]
        self._k44 = constants[44]
        self._k45 = constants[45]
        self._k46 = constants[46]
        self._k47 = constants[47]
        self._k48 = constants[48]
        self._k49 = constants[49]
        self._k50 = constants[50]
        self._k51 = constants[51]
        self._k52 = constants[52]
        self._k53 = constants[53]
        self._k54 = constants[54]
        self._k55 = constants[55]
        self._k56 = constants[56]
        self._k57 = constants[57]
        self._k58 = constants[58]
        self._k59 = constants[59]
        self._k60 = constants[60]
        self._k61 = constants[61]
        self._k62 = constants[62]
        self._k63 = constants[63]
        self._k64 = constants[64]
        self._k65 = constants[65]
        self._k66 = constants[66]
        self._k67 = constants[67]
        self._k68 = constants[68]
        self._k69 = constants[69]
        self._k70 = constants[70]
        self._k71 = constants[71]
        self._k72 = constants[72]
        self._k73 = constants[73]
        self._k74 = constants[74]
        self._k75 = constants[75]
        self._k76 = constants[76]
        self._k77 = constants[77]
        self._k78 = constants[78]
        self._k79 = constants[79]
        self._k80 = constants[80]
        self._k81 = constants[81]
        self._k82 = constants[82]
        self._k83 = constants[83]
        self._k84 = constants[84]
        self._k85 = constants[85]
        self._k86 = constants[86]
        self._k87 = constants[87]
        self._k88 = constants[88]
        self._k89 = constants[89]
        self._k90 = constants[90]
        self._k91 = constants[91]
        self._k92 = constants[92]
        self._k93 = constants[93]
        self._k94 = constants[94]
        self._k95 = constants[95]
        self._k96 = constants[96]
        self._k97 = constants[97]
        self._k98 = constants[98]
        self._k99 = constants[99]
        self._k100 = constants[100]
        self._k101 = constants[101]
        self._k102 = constants[102]
        self._k103 = constants[103]
        self._k104 = constants[104]
        self._k105 = constants[105]
        self._k106 = constants[106]
        self._k107 = constants[107]
        self._k108 = constants[108]
        self._k109 = constants[109]
        self._k110 = constants[110]
        self._k111 = constants[111]
        self._k112 = constants[112]
        self._k113 = constants[113]
        self._k114 = constants[114]
        self._k115 = constants[115]
        self._k116 = constants[116]
        self._k117 = constants[117]
        self._k118 = constants[118]
        self._k119 = constants[119]
        self._k120 = constants[120]
        self._k121 = constants[121]
        self._k122 = constants[122]
        self._k123 = constants[123]
        self._k124 = constants[124]
        self._k125 = constants[125]
        self._k126 = constants[126]
        self._k127 = constants[127]
        self._k128 = constants[128]
        self._k129 = constants[129]
        self._k130 = constants[130]
        self._k131 = constants[131]
        self._k132 = constants[132]
        self._k133 = constants[133]
        self._k134 = constants[134]
        self._k135 = constants[135]
        self._k136 = constants[136]
        self._k137 = constants[137]
        self._k138 = constants[138]
        self._k139 = constants[139]
        self._k140 = constants[140]
        self._k141 = constants[141]
        self._k142 = constants[142]

    def hold(self, s0, rates, twist_rate):
        cdef double a1, a2, a3, a4, aw, ax, ay, b1, b2, b3, b4, bw, bx, by, c, c1, c2, c3, c4, om, om1, om2, om3, px1, px2, px3, px4, py1, py2, py3, py4, r1, r2, r3, r4, rw, rx, ry, s, s1, s2, s3, s4, speed, th, th0, vx, vx0, vx1, vx2, vx3, vy, vy0, vy1, vy2, vy3, w0, x, y
        r1, r2, r3, r4 = rates
        r1 = self._k0 if r1 > self._k1 else self._k2 if r1 < self._k3 else r1
        r2 = self._k4 if r2 > self._k5 else self._k6 if r2 < self._k7 else r2
        r3 = self._k8 if r3 > self._k9 else self._k10 if r3 < self._k11 else r3
        r4 = self._k12 if r4 > self._k13 else self._k14 if r4 < self._k15 else r4
        x, y, th0, b1, b2, b3, b4, vx0, vy0, w0 = s0
        ax, ay, aw = twist_rate
        a1, a2, a3, a4 = (b1 + self._k16 * r1, b2 + self._k17 * r2, b3 + self._k18 * r3, b4 + self._k19 * r4)
        c1, c2, c3, c4, s1, s2, s3, s4 = (_cos(a1), _cos(a2), _cos(a3), _cos(a4), _sin(a1), _sin(a2), _sin(a3), _sin(a4))
        vx, vy, om = (vx0 + ax * self._k20, vy0 + ay * self._k21, w0 + aw * self._k22)
        speed = c1 * (vx - om * self._k23) + s1 * (vy + om * self._k24)
        px1, py1 = (speed * c1, speed * s1)
        speed = c2 * (vx - om * self._k25) + s2 * (vy + om * self._k26)
        px2, py2 = (speed * c2, speed * s2)
        speed = c3 * (vx - om * self._k27) + s3 * (vy + om * self._k28)
        px3, py3 = (speed * c3, speed * s3)
        speed = c4 * (vx - om * self._k29) + s4 * (vy + om * self._k30)
        px4, py4 = (speed * c4, speed * s4)
        bx = self._k31 + px1 + px2 + px3 + px4
        by = self._k32 + py1 + py2 + py3 + py4
        bw = self._k33 + (self._k34 * py1 - self._k35 * px1) + (self._k36 * py2 - self._k37 * px2) + (self._k38 * py3 - self._k39 * px3) + (self._k40 * py4 - self._k41 * px4)
        rx = self._k42 * bx + self._k43 * by + self._k44 * bw
        ry = self._k45 * bx + self._k46 * by + self._k47 * bw
        rw = self._k48 * bx + self._k49 * by + self._k50 * bw
        vx1, vy1, om1 = (rx, ry, rw)
        a1, a2, a3, a4 = (b1 + self._k51 * r1, b2 + self._k52 * r2, b3 + self._k53 * r3, b4 + self._k54 * r4)
        c1, c2, c3, c4, s1, s2, s3, s4 = (_cos(a1), _cos(a2), _cos(a3), _cos(a4), _sin(a1), _sin(a2), _sin(a3), _sin(a4))
        vx, vy, om = (vx0 + ax * self._k55, vy0 + ay * self._k56, w0 + aw * self._k57)
        speed = c1 * (vx - om * self._k58) + s1 * (vy + om * self._k59)
        px1, py1 = (speed * c1, speed * s1)
        speed = c2 * (vx - om * self._k60) + s2 * (vy + om * self._k61)
        px2, py2 = (speed * c2, speed * s2)
        speed = c3 * (vx - om * self._k62) + s3 * (vy + om * self._k63)
        px3, py3 = (speed * c3, speed * s3)
        speed = c4 * (vx - om * self._k64) + s4 * (vy + om * self._k65)
        px4, py4 = (speed * c4, speed * s4)
        bx = self._k66 + px1 + px2 + px3 + px4
        by = self._k67 + py1 + py2 + py3 + py4
        bw = self._k68 + (self._k69 * py1 - self._k70 * px1) + (self._k71 * py2 - self._k72 * px2) + (self._k73 * py3 - self._k74 * px3) + (self._k75 * py4 - self._k76 * px4)
        rx = self._k77 * bx + self._k78 * by + self._k79 * bw
        ry = self._k80 * bx + self._k81 * by + self._k82 * bw
        rw = self._k83 * bx + self._k84 * by + self._k85 * bw
        vx2, vy2, om2 = (rx, ry, rw)
        a1, a2, a3, a4 = (b1 + self._k86 * r1, b2 + self._k87 * r2, b3 + self._k88 * r3, b4 + self._k89 * r4)
        c1, c2, c3, c4, s1, s2, s3, s4 = (_cos(a1), _cos(a2), _cos(a3), _cos(a4), _sin(a1), _sin(a2), _sin(a3), _sin(a4))
        vx, vy, om = (vx0 + ax * self._k90, vy0 + ay * self._k91, w0 + aw * self._k92)
        speed = c1 * (vx - om * self._k93) + s1 * (vy + om * self._k94)
        px1, py1 = (speed * c1, speed * s1)
        speed = c2 * (vx - om * self._k95) + s2 * (vy + om * self._k96)
        px2, py2 = (speed * c2, speed * s2)
        speed = c3 * (vx - om * self._k97) + s3 * (vy + om * self._k98)
        px3, py3 = (speed * c3, speed * s3)
        speed = c4 * (vx - om * self._k99) + s4 * (vy + om * self._k100)
        px4, py4 = (speed * c4, speed * s4)
        bx = self._k101 + px1 + px2 + px3 + px4
        by = self._k102 + py1 + py2 + py3 + py4
        bw = self._k103 + (self._k104 * py1 - self._k105 * px1) + (self._k106 * py2 - self._k107 * px2) + (self._k108 * py3 - self._k109 * px3) + (self._k110 * py4 - self._k111 * px4)
        rx = self._k112 * bx + self._k113 * by + self._k114 * bw
        ry = self._k115 * bx + self._k116 * by + self._k117 * bw
        rw = self._k118 * bx + self._k119 * by + self._k120 * bw
        vx3, vy3, om3 = (rx, ry, rw)
        th = th0 + self._k121 * (self._k122 * om1 + self._k123 * om2 + self._k124 * om3)
        c, s = (_cos(th), _sin(th))
        x += self._k125 * (c * vx1 - s * vy1)
        y += self._k126 * (s * vx1 + c * vy1)
        th = th0 + self._k127 * (self._k128 * om1 + self._k129 * om2 + self._k130 * om3)
        c, s = (_cos(th), _sin(th))
        x += self._k131 * (c * vx2 - s * vy2)
        y += self._k132 * (s * vx2 + c * vy2)
        th = th0 + self._k133 * (self._k134 * om1 + self._k135 * om2 + self._k136 * om3)
        c, s = (_cos(th), _sin(th))
        x += self._k137 * (c * vx3 - s * vy3)
        y += self._k138 * (s * vx3 + c * vy3)
        return [x, y, th, b1 + self._k139 * r1, b2 + self._k140 * r2, b3 + self._k141 * r3, b4 + self._k142 * r4, vx3, vy3, om3]


cdef class K1e8bda79c41cba06:
    """The kernel of ``guard`` (shape 1e8bda79c41cba06)."""
    cdef double _k0, _k1, _k2, _k3

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]

    def guard(self, v):
        return abs(v['heading_error']) < self._k0 and abs(v['eta12']) >= self._k1 and (abs(v['beta1']) < self._k2) and (abs(v['beta2']) < self._k3)


cdef class K360b061907b43bdd:
    """The kernel of ``guard`` (shape 360b061907b43bdd)."""
    cdef double _k0, _k1, _k2

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]

    def guard(self, v):
        return (abs(v['beta3']) >= self._k0 or abs(v['beta4']) >= self._k1) and abs(v['heading_error']) < self._k2


cdef class K3d98644e616593b8:
    """The kernel of ``apply`` (shape 3d98644e616593b8)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7, _k8, _k9, _k10, _k11, _k12, _k13, _k14, _k15, _k16, _k17, _k18, _k19, _k20, _k21, _k22, _k23, _k24, _k25, _k26, _k27, _k28, _k29, _k30, _k31, _k32, _k33, _k34, _k35, _k36, _k37, _k38, _k39, _k40, _k41, _k42, _k43, _k44, _k45, _k46, _k47, _k48, _k49, _k50, _k51, _k52, _k53, _k54, _k55, _k56, _k57, _k58, _k59, _k60, _k61, _k62, _k63, _k64, _k65, _k66, _k67, _k68, _k69, _k70, _k71, _k72, _k73, _k74, _k75, _k76, _k77, _k78, _k79, _k80, _k81, _k82, _k83, _k84, _k85, _k86, _k87, _k88, _k89, _k90, _k91, _k92, _k93, _k94, _k95, _k96, _k97, _k98, _k99, _k100, _k101, _k102, _k103, _k104, _k105, _k106
    cdef object _o0, _o1, _o2, _o3, _o4, _o5, _o6, _o7, _o8, _o9

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._k8 = constants[8]
        self._k9 = constants[9]
        self._k10 = constants[10]
        self._k11 = constants[11]
        self._k12 = constants[12]
        self._k13 = constants[13]
        self._k14 = constants[14]
        self._k15 = constants[15]
        self._k16 = constants[16]
        self._k17 = constants[17]
        self._k18 = constants[18]
        self._k19 = constants[19]
        self._k20 = constants[20]
        self._k21 = constants[21]
        self._k22 = constants[22]
        self._k23 = constants[23]
        self._k24 = constants[24]
        self._k25 = constants[25]
        self._k26 = constants[26]
        self._k27 = constants[27]
        self._k28 = constants[28]
        self._k29 = constants[29]
        self._k30 = constants[30]
        self._k31 = constants[31]
        self._k32 = constants[32]
        self._k33 = constants[33]
        self._k34 = constants[34]
        self._k35 = constants[35]
        self._k36 = constants[36]
        self._k37 = constants[37]
        self._k38 = constants[38]
        self._k39 = constants[39]
        self._k40 = constants[40]
        self._k41 = constants[41]
        self._k42 = constants[42]
        self._k43 = constants[43]
        self._k44 = constants[44]
        self._k45 = constants[45]
        self._k46 = constants[46]
        self._k47 = constants[47]
        self._k48 = constants[48]
        self._k49 = constants[49]
        self._k50 = constants[50]
        self._k51 = constants[51]
        self._k52 = constants[52]
        self._k53 = constants[53]
        self._k54 = constants[54]
        self._k55 = constants[55]
        self._k56 = constants[56]
        self._k57 = constants[57]
        self._k58 = constants[58]
        self._k59 = constants[59]
        self._k60 = constants[60]
        self._k61 = constants[61]
        self._k62 = constants[62]
        self._k63 = constants[63]
        self._k64 = constants[64]
        self._k65 = constants[65]
        self._k66 = constants[66]
        self._k67 = constants[67]
        self._k68 = constants[68]
        self._k69 = constants[69]
        self._k70 = constants[70]
        self._k71 = constants[71]
        self._k72 = constants[72]
        self._k73 = constants[73]
        self._k74 = constants[74]
        self._k75 = constants[75]
        self._k76 = constants[76]
        self._k77 = constants[77]
        self._k78 = constants[78]
        self._k79 = constants[79]
        self._k80 = constants[80]
        self._k81 = constants[81]
        self._k82 = constants[82]
        self._k83 = constants[83]
        self._k84 = constants[84]
        self._k85 = constants[85]
        self._k86 = constants[86]
        self._k87 = constants[87]
        self._k88 = constants[88]
        self._k89 = constants[89]
        self._k90 = constants[90]
        self._k91 = constants[91]
        self._k92 = constants[92]
        self._k93 = constants[93]
        self._k94 = constants[94]
        self._k95 = constants[95]
        self._k96 = constants[96]
        self._k97 = constants[97]
        self._k98 = constants[98]
        self._k99 = constants[99]
        self._k100 = constants[100]
        self._k101 = constants[101]
        self._k102 = constants[102]
        self._k103 = constants[103]
        self._k104 = constants[104]
        self._k105 = constants[105]
        self._k106 = constants[106]
        self._o0 = objects[0]
        self._o1 = objects[1]
        self._o2 = objects[2]
        self._o3 = objects[3]
        self._o4 = objects[4]
        self._o5 = objects[5]
        self._o6 = objects[6]
        self._o7 = objects[7]
        self._o8 = objects[8]
        self._o9 = objects[9]

    def apply(self, values, out, previous):
        cdef double along, angle, angle0, angle1, angle2, angle3, aw, ax, ay, b, change, last, nw, nx, ny, rate, rate0, rate1, rate2, rate3, sq, step, target, ux, uy, vx, vy, w
        vectors = out.__dict__
        follow = out.follow_twist
        wanted = limited = None
        twist_rate = vectors[self._o3]
        ax, ay, aw = twist_rate if twist_rate.__class__ is tuple else self._o4(twist_rate)
        vx, vy, w = (values[7], values[8], values[9])
        saturation = []
        sq = vx * vx + vy * vy + w * w
        along = ax * vx + ay * vy + aw * w
        nx, ny, nw = (vx + self._k104 * ax, vy + self._k104 * ay, w + self._k104 * aw)
        if sq > self._k0 and along > self._k1:
            if (_hypot(nx, ny) + abs(nw) * self._k105) * (self._k2 + self._k3) > self._k106:
                demanded = [self._o6(nx - nw * y, ny + nw * x) for x, y in self._o0]
                if max(demanded) > self._k106:
                    ax, ay, aw = (ax - along / sq * vx, ay - along / sq * vy, aw - along / sq * w)
                    nx, ny, nw = (vx + self._k104 * ax, vy + self._k104 * ay, w + self._k104 * aw)
                    saturation += [self._o2('wheel_speed', i, v, self._k106) for i, v in enumerate(demanded) if self._o5(v, self._k106)]
        ux, uy = (nx - nw * self._k4, ny + nw * self._k5)
        last = previous[0]
        if follow and ux * ux + uy * uy > self._k6:
            b = values[3]
            change = _pymod(_atan2(uy, ux) - b, self._k7)
            if change > self._k8:
                change -= self._k9
            rate = change / self._k10
            if rate > self._k11:
                demand, rate = (rate, self._k12)
            elif rate < self._k13:
                demand, rate = (-rate, self._k14)
            else:
                demand = None
            target = b + change
        else:
            if wanted is None:
                wanted = self._o4(vectors[self._o1])
            rate = wanted[0]
            if rate > self._k15:
                demand, rate = (rate, self._k16)
            elif rate < self._k17:
                demand, rate = (-rate, self._k18)
            else:
                demand = None
            target = last + rate * self._k19
        step = _pymod(target - last, self._k20)
        if step > self._k21:
            step -= self._k22
        if step > self._k23 or step < self._k24:
            angle = last + self._k25 if step > self._k26 else last - self._k27
            limited = (limited or []) + [(0, self._k28 if demand is None else demand, step)]
        else:
            angle = last + step
            if demand is not None:
                limited = (limited or []) + [(0, demand, step)]
        rate0, angle0 = (rate, angle)
        ux, uy = (nx - nw * self._k29, ny + nw * self._k30)
        last = previous[1]
        if follow and ux * ux + uy * uy > self._k31:
            b = values[4]
            change = _pymod(_atan2(uy, ux) - b, self._k32)
            if change > self._k33:
                change -= self._k34
            rate = change / self._k35
            if rate > self._k36:
                demand, rate = (rate, self._k37)
            elif rate < self._k38:
                demand, rate = (-rate, self._k39)
            else:
                demand = None
            target = b + change
        else:
            if wanted is None:
                wanted = self._o4(vectors[self._o1])
            rate = wanted[1]
            if rate > self._k40:
                demand, rate = (rate, self._k41)
            elif rate < self._k42:
                demand, rate = (-rate, self._k43)
            else:
                demand = None
            target = last + rate * self._k44
        step = _pymod(target - last, self._k45)
        if step > self._k46:
            step -= self._k47
        if step > self._k48 or step < self._k49:
            angle = last + self._k50 if step > self._k51 else last - self._k52
            limited = (limited or []) + [(1, self._k53 if demand is None else demand, step)]
        else:
            angle = last + step
            if demand is not None:
                limited = (limited or []) + [(1, demand, step)]
        rate1, angle1 = (rate, angle)
        ux, uy = (nx - nw * self._k54, ny + nw * self._k55)
        last = previous[2]
        if follow and ux * ux + uy * uy > self._k56:
            b = values[5]
            change = _pymod(_atan2(uy, ux) - b, self._k57)
            if change > self._k58:
                change -= self._k59
            rate = change / self._k60
            if rate > self._k61:
                demand, rate = (rate, self._k62)
            elif rate < self._k63:
                demand, rate = (-rate, self._k64)
            else:
                demand = None
            target = b + change
        else:
            if wanted is None:
                wanted = self._o4(vectors[self._o1])
            rate = wanted[2]
            if rate > self._k65:
                demand, rate = (rate, self._k66)
            elif rate < self._k67:
                demand, rate = (-rate, self._k68)
            else:
                demand = None
            target = last + rate * self._k69
        step = _pymod(target - last, self._k70)
        if step > self._k71:
            step -= self._k72
        if step > self._k73 or step < self._k74:
            angle = last + self._k75 if step > self._k76 else last - self._k77
            limited = (limited or []) + [(2, self._k78 if demand is None else demand, step)]
        else:
            angle = last + step
            if demand is not None:
                limited = (limited or []) + [(2, demand, step)]
        rate2, angle2 = (rate, angle)
        ux, uy = (nx - nw * self._k79, ny + nw * self._k80)
        last = previous[3]
        if follow and ux * ux + uy * uy > self._k81:
            b = values[6]
            change = _pymod(_atan2(uy, ux) - b, self._k82)
            if change > self._k83:
                change -= self._k84
            rate = change / self._k85
            if rate > self._k86:
                demand, rate = (rate, self._k87)
            elif rate < self._k88:
                demand, rate = (-rate, self._k89)
            else:
                demand = None
            target = b + change
        else:
            if wanted is None:
                wanted = self._o4(vectors[self._o1])
            rate = wanted[3]
            if rate > self._k90:
                demand, rate = (rate, self._k91)
            elif rate < self._k92:
                demand, rate = (-rate, self._k93)
            else:
                demand = None
            target = last + rate * self._k94
        step = _pymod(target - last, self._k95)
        if step > self._k96:
            step -= self._k97
        if step > self._k98 or step < self._k99:
            angle = last + self._k100 if step > self._k101 else last - self._k102
            limited = (limited or []) + [(3, self._k103 if demand is None else demand, step)]
        else:
            angle = last + step
            if demand is not None:
                limited = (limited or []) + [(3, demand, step)]
        rate3, angle3 = (rate, angle)
        rates, command = ([rate0, rate1, rate2, rate3], [angle0, angle1, angle2, angle3])
        if limited:
            saturation += self._o9(limited)
        torques = None
        angles = command
        return (rates, command, angles, self._o7(self._o8, command, nx, ny, nw), (ax, ay, aw), torques, saturation)


cdef class K3e196c8e04ab440b:
    """The kernel of ``form`` (shape 3e196c8e04ab440b)."""
    cdef double _k0, _k1, _k2

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]

    def form(self, x):
        cdef double v, x0, x1
        x0, x1 = x
        v = (self._k0 * x0 + self._k1 * x1) * x0 + self._k2 * x1 * x1
        return v


cdef class K52f3089c70c05d14:
    """The kernel of ``law`` (shape 52f3089c70c05d14)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7, _k8, _k9, _k10, _k11, _k12, _k13, _k14, _k15, _k16, _k17, _k18, _k19, _k20, _k21, _k22, _k23, _k24, _k25, _k26, _k27, _k28, _k29, _k30, _k31, _k32, _k33, _k34, _k35, _k36, _k37, _k38, _k39, _k40, _k41, _k42, _k43, _k44, _k45, _k46, _k47, _k48, _k49
    cdef object _o0, _o1

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._k8 = constants[8]
        self._k9 = constants[9]
        self._k10 = constants[10]
        self._k11 = constants[11]
        self._k12 = constants[12]
        self._k13 = constants[13]
        self._k14 = constants[14]
        self._k15 = constants[15]
        self._k16 = constants[16]
        self._k17 = constants[17]
        self._k18 = constants[18]
        self._k19 = constants[19]
        self._k20 = constants[20]
        self._k21 = constants[21]
        self._k22 = constants[22]
        self._k23 = constants[23]
        self._k24 = constants[24]
        self._k25 = constants[25]
        self._k26 = constants[26]
        self._k27 = constants[27]
        self._k28 = constants[28]
        self._k29 = constants[29]
        self._k30 = constants[30]
        self._k31 = constants[31]
        self._k32 = constants[32]
        self._k33 = constants[33]
        self._k34 = constants[34]
        self._k35 = constants[35]
        self._k36 = constants[36]
        self._k37 = constants[37]
        self._k38 = constants[38]
        self._k39 = constants[39]
        self._k40 = constants[40]
        self._k41 = constants[41]
        self._k42 = constants[42]
        self._k43 = constants[43]
        self._k44 = constants[44]
        self._k45 = constants[45]
        self._k46 = constants[46]
        self._k47 = constants[47]
        self._k48 = constants[48]
        self._k49 = constants[49]
        self._o0 = objects[0]
        self._o1 = objects[1]

    def law(self, values, ref, error):
        cdef double along, aw, ax, ay, c, dx, dy, e0, e1, e2, e3, e4, e5, floor, ft, fx, fy, kt, kx, ky, rate, rate0, rate1, rate2, rate3, s, speed, theta, ux, uy, v, vx, vy, w, x, y
        e0, e1, e2, e3, e4, e5 = error
        kx = self._k0 * e0 + self._k1 * e1 + self._k2 * e2 + self._k3 * e3 + self._k4 * e4 + self._k5 * e5
        ky = self._k6 * e0 + self._k7 * e1 + self._k8 * e2 + self._k9 * e3 + self._k10 * e4 + self._k11 * e5
        kt = self._k12 * e0 + self._k13 * e1 + self._k14 * e2 + self._k15 * e3 + self._k16 * e4 + self._k17 * e5
        fx, fy, ft = (ref[6] + kx, ref[7] + ky, ref[8] + kt)
        theta, vx, vy, w = (values[2], values[7], values[8], values[9])
        c, s = (_cos(theta), _sin(theta))
        ax = c * fx + s * fy + w * vy
        ay = -s * fx + c * fy - w * vx
        aw = ft
        floor = self._k18
        x, y = (self._k19, self._k20)
        ux, uy = (vx - w * y, vy + w * x)
        dx, dy = (ax - aw * y, ay + aw * x)
        rate = (ux * dy - uy * dx) / (ux * ux + uy * uy + floor)
        rate0 = rate
        x, y = (self._k21, self._k22)
        ux, uy = (vx - w * y, vy + w * x)
        dx, dy = (ax - aw * y, ay + aw * x)
        rate = (ux * dy - uy * dx) / (ux * ux + uy * uy + floor)
        rate1 = rate
        x, y = (self._k23, self._k24)
        ux, uy = (vx - w * y, vy + w * x)
        dx, dy = (ax - aw * y, ay + aw * x)
        rate = (ux * dy - uy * dx) / (ux * ux + uy * uy + floor)
        rate2 = rate
        x, y = (self._k25, self._k26)
        ux, uy = (vx - w * y, vy + w * x)
        dx, dy = (ax - aw * y, ay + aw * x)
        rate = (ux * dy - uy * dx) / (ux * ux + uy * uy + floor)
        rate3 = rate
        speed = _hypot(vx, vy)
        along = (ax * vx + ay * vy) / speed if speed > self._k27 else self._k28
        v = (self._k29 * e0 + self._k30 * e1 + self._k31 * e2 + self._k32 * e3 + self._k33 * e4 + self._k34 * e5) * e0 + (self._k35 * e1 + self._k36 * e2 + self._k37 * e3 + self._k38 * e4 + self._k39 * e5) * e1 + (self._k40 * e2 + self._k41 * e3 + self._k42 * e4 + self._k43 * e5) * e2 + (self._k44 * e3 + self._k45 * e4 + self._k46 * e5) * e3 + (self._k47 * e4 + self._k48 * e5) * e4 + self._k49 * e5 * e5
        return self._o0((ax, ay, aw), [rate0, rate1, rate2, rate3], error, along, lyapunov=v)


cdef class K59e0de51e1549051:
    """The kernel of ``guard`` (shape 59e0de51e1549051)."""
    cdef double _k0

    def __init__(self, constants, objects):
        self._k0 = constants[0]

    def guard(self, v):
        return abs(v['heading_error']) < self._k0


cdef class K67e6879aee4fa540:
    """The kernel of ``guard`` (shape 67e6879aee4fa540)."""
    cdef double _k0, _k1, _k2, _k3, _k4

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]

    def guard(self, v):
        return (abs(v['beta3']) >= self._k0 or abs(v['beta4']) >= self._k1) and (abs(v['beta1']) >= self._k2 or abs(v['beta2']) >= self._k3) and (abs(v['heading_error']) >= self._k4)


cdef class K6d0bdcf9fbb7de81:
    """The kernel of ``first`` (shape 6d0bdcf9fbb7de81)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7
    cdef object _o0

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._o0 = objects[0]

    def first(self, v, labels):
        if self._o0 in labels:
            return 0
        t0 = abs(v['beta3']) >= self._k0 or abs(v['beta4']) >= self._k1
        if t0 and abs(v['beta1']) < self._k2 and (abs(v['beta2']) < self._k3):
            return 1
        if t0 and abs(v['heading_error']) < self._k4:
            return 2
        if t0 and (abs(v['beta1']) >= self._k5 or abs(v['beta2']) >= self._k6) and (abs(v['heading_error']) >= self._k7):
            return 3
        return -1


cdef class K6d27ec3ffcf12615:
    """The kernel of ``form`` (shape 6d27ec3ffcf12615)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7, _k8, _k9

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._k8 = constants[8]
        self._k9 = constants[9]

    def form(self, x):
        cdef double v, x0, x1, x2, x3
        x0, x1, x2, x3 = x
        v = (self._k0 * x0 + self._k1 * x1 + self._k2 * x2 + self._k3 * x3) * x0 + (self._k4 * x1 + self._k5 * x2 + self._k6 * x3) * x1 + (self._k7 * x2 + self._k8 * x3) * x2 + self._k9 * x3 * x3
        return v


cdef class K703f7c07475a394f:
    """The kernel of ``form`` (shape 703f7c07475a394f)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7, _k8, _k9, _k10, _k11, _k12, _k13, _k14, _k15, _k16, _k17, _k18, _k19, _k20

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._k8 = constants[8]
        self._k9 = constants[9]
        self._k10 = constants[10]
        self._k11 = constants[11]
        self._k12 = constants[12]
        self._k13 = constants[13]
        self._k14 = constants[14]
        self._k15 = constants[15]
        self._k16 = constants[16]
        self._k17 = constants[17]
        self._k18 = constants[18]
        self._k19 = constants[19]
        self._k20 = constants[20]

    def form(self, x):
        cdef double v, x0, x1, x2, x3, x4, x5
        x0, x1, x2, x3, x4, x5 = x
        v = (self._k0 * x0 + self._k1 * x1 + self._k2 * x2 + self._k3 * x3 + self._k4 * x4 + self._k5 * x5) * x0 + (self._k6 * x1 + self._k7 * x2 + self._k8 * x3 + self._k9 * x4 + self._k10 * x5) * x1 + (self._k11 * x2 + self._k12 * x3 + self._k13 * x4 + self._k14 * x5) * x2 + (self._k15 * x3 + self._k16 * x4 + self._k17 * x5) * x3 + (self._k18 * x4 + self._k19 * x5) * x4 + self._k20 * x5 * x5
        return v


cdef class K7dcfef0ba671eba1:
    """The kernel of ``first`` (shape 7dcfef0ba671eba1)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7, _k8, _k9, _k10, _k11

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._k8 = constants[8]
        self._k9 = constants[9]
        self._k10 = constants[10]
        self._k11 = constants[11]

    def first(self, v, labels):
        t0 = v['speed'] >= self._k0
        if t0 and (abs(v['beta1']) >= self._k1 or abs(v['beta2']) >= self._k2) and (abs(v['beta3']) >= self._k3 or abs(v['beta4']) >= self._k4) and (abs(v['heading_error']) < self._k5):
            return 0
        t1 = abs(v['eta12']) >= self._k6
        if t1 and abs(v['beta1']) < self._k7 and (abs(v['beta2']) < self._k8):
            return 1
        t2 = abs(v['eta34']) >= self._k9
        if t2 and abs(v['beta3']) < self._k10 and (abs(v['beta4']) < self._k11):
            return 2
        return -1


cdef class K801585e5a8e3f680:
    """The kernel of ``guard`` (shape 801585e5a8e3f680)."""
    cdef double _k0, _k1, _k2

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]

    def guard(self, v):
        return (abs(v['beta1']) >= self._k0 or abs(v['beta2']) >= self._k1) and abs(v['heading_error']) < self._k2


cdef class K818089612ed2f6ae:
    """The kernel of ``path_bending`` (shape 818089612ed2f6ae)."""
    cdef double _k0, _k1, _k2
    cdef object _o0

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._o0 = objects[0]

    def path_bending(self, table, double u):
        cdef double c1, c5, dd, ddd, dddx, dddy, ddth, ddx, ddy, den, dth, dx, dy, end, h, k2, k3, k4, l3, l4, m4, near, num, raw, s, shift
        knots, end, last, hx, hy, hd, tangent, unwrap, shift = table
        u = self._k0 if self._k1 > u else end if end < u else u
        j = self._o0(knots, u) - 1
        if last < j:
            j = last
        s = u - knots[j]
        _, c1, _, _, _, c5, k2, k3, k4, l3, l4, m4 = hx[j]
        dx = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
        ddx = k2 + s * (l3 + s * (l4 + s * 20 * c5))
        dddx = l3 + s * (m4 + s * 60 * c5)
        _, c1, _, _, _, c5, k2, k3, k4, l3, l4, m4 = hy[j]
        dy = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
        ddy = k2 + s * (l3 + s * (l4 + s * 20 * c5))
        dddy = l3 + s * (m4 + s * 60 * c5)
        _, c1, _, _, _, c5, k2, k3, k4, l3, l4, m4 = hd[j]
        dd = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
        ddd = k2 + s * (l3 + s * (l4 + s * 20 * c5))
        _ = l3 + s * (m4 + s * 60 * c5)
        if not tangent:
            dth, ddth = (dd, ddd)
        else:
            den = dx * dx + dy * dy
            num = dx * ddy - dy * ddx
            dth = num / den + dd
            ddth = ((dx * dddy - dy * dddx) * den - num * self._k2 * (dx * ddx + dy * ddy)) / (den * den) + ddd
        return (dx, dy, dth, ddx, ddy, ddth)


cdef class K84028bca83680877:
    """The kernel of ``sigma_terms`` (shape 84028bca83680877)."""

    def __init__(self, constants, objects):
        pass

    def sigma_terms(self, b1, b2, p1, p2, *, derivative=True):
        cdef double x1, x2, y1, y2
        x1, y1 = p1
        x2, y2 = p2
        c1, s1, c2, s2 = (math.cos(b1), math.sin(b1), math.cos(b2), math.sin(b2))
        k1 = x1 * c1 + y1 * s1
        k2 = x2 * c2 + y2 * s2
        g0, g1, g2 = (k1 * c2 - k2 * c1, k1 * s2 - k2 * s1, s1 * c2 - c1 * s2)
        if not derivative:
            return ((g0, g1, g2), None)
        d1 = y1 * c1 - x1 * s1
        d2 = y2 * c2 - x2 * s2
        cos12 = c1 * c2 + s1 * s2
        n00, n01 = (d1 * c2 + k2 * s1, -k1 * s2 - d2 * c1)
        n10, n11 = (d1 * s2 - k2 * c1, k1 * c2 - d2 * s1)
        n20, n21 = (cos12, -cos12)
        return ((g0, g1, g2), ((n00, n01), (n10, n11), (n20, n21)))


cdef class K86e99c6451eaa07d:
    """The kernel of ``measure`` (shape 86e99c6451eaa07d)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7, _k8, _k9, _k10, _k11, _k12, _k13, _k14, _k15, _k16, _k17, _k18, _k19, _k20, _k21, _k22, _k23, _k24, _k25, _k26, _k27, _k28, _k29, _k30, _k31, _k32, _k33, _k34, _k35, _k36, _k37, _k38, _k39
    cdef object _o0, _o1

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._k8 = constants[8]
        self._k9 = constants[9]
        self._k10 = constants[10]
        self._k11 = constants[11]
        self._k12 = constants[12]
        self._k13 = constants[13]
        self._k14 = constants[14]
        self._k15 = constants[15]
        self._k16 = constants[16]
        self._k17 = constants[17]
        self._k18 = constants[18]
        self._k19 = constants[19]
        self._k20 = constants[20]
        self._k21 = constants[21]
        self._k22 = constants[22]
        self._k23 = constants[23]
        self._k24 = constants[24]
        self._k25 = constants[25]
        self._k26 = constants[26]
        self._k27 = constants[27]
        self._k28 = constants[28]
        self._k29 = constants[29]
        self._k30 = constants[30]
        self._k31 = constants[31]
        self._k32 = constants[32]
        self._k33 = constants[33]
        self._k34 = constants[34]
        self._k35 = constants[35]
        self._k36 = constants[36]
        self._k37 = constants[37]
        self._k38 = constants[38]
        self._k39 = constants[39]
        self._o0 = objects[0]
        self._o1 = objects[1]

    def measure(self, values, reference):
        cdef double b1, b2, beta1, beta2, beta3, beta4, c1, c2, e, eta, eta12, eta34, g0, g1, g2, heading, k1, k2, m1, m2, m3, m4, norm2, s1, s2, vx, vy, w, worst, x1, x2, y1, y2
        vx, vy, w = (values[7], values[8], values[9])
        m1 = _pymod(values[3], self._k0)
        m2 = _pymod(values[4], self._k1)
        m3 = _pymod(values[5], self._k2)
        m4 = _pymod(values[6], self._k3)
        beta1 = m1 - self._k4 if m1 > self._k5 else m1
        beta2 = m2 - self._k6 if m2 > self._k7 else m2
        beta3 = m3 - self._k8 if m3 > self._k9 else m3
        beta4 = m4 - self._k10 if m4 > self._k11 else m4
        b1, b2 = (values[3], values[4])
        x1, y1, x2, y2 = (self._k12, self._k13, self._k14, self._k15)
        c1, s1, c2, s2 = (_cos(b1), _sin(b1), _cos(b2), _sin(b2))
        k1 = x1 * c1 + y1 * s1
        k2 = x2 * c2 + y2 * s2
        g0, g1, g2 = (k1 * c2 - k2 * c1, k1 * s2 - k2 * s1, s1 * c2 - c1 * s2)
        norm2 = g0 * g0 + g1 * g1 + g2 * g2
        eta = self._k16 if norm2 <= self._k17 else (vx * g0 + vy * g1 + w * g2) / norm2
        eta12 = eta
        b1, b2 = (values[5], values[6])
        x1, y1, x2, y2 = (self._k18, self._k19, self._k20, self._k21)
        c1, s1, c2, s2 = (_cos(b1), _sin(b1), _cos(b2), _sin(b2))
        k1 = x1 * c1 + y1 * s1
        k2 = x2 * c2 + y2 * s2
        g0, g1, g2 = (k1 * c2 - k2 * c1, k1 * s2 - k2 * s1, s1 * c2 - c1 * s2)
        norm2 = g0 * g0 + g1 * g1 + g2 * g2
        eta = self._k22 if norm2 <= self._k23 else (vx * g0 + vy * g1 + w * g2) / norm2
        eta34 = eta
        heading = _pymod(reference.values[2] - values[2], self._k24)
        heading = heading - self._k25 if heading > self._k26 else heading
        worst = self._k27
        e = abs(m1 - m2)
        if e > self._k28:
            e = self._k29 - e
        if e > worst:
            worst = e
        e = abs(m1 - m3)
        if e > self._k30:
            e = self._k31 - e
        if e > worst:
            worst = e
        e = abs(m1 - m4)
        if e > self._k32:
            e = self._k33 - e
        if e > worst:
            worst = e
        e = abs(m2 - m3)
        if e > self._k34:
            e = self._k35 - e
        if e > worst:
            worst = e
        e = abs(m2 - m4)
        if e > self._k36:
            e = self._k37 - e
        if e > worst:
            worst = e
        e = abs(m3 - m4)
        if e > self._k38:
            e = self._k39 - e
        if e > worst:
            worst = e
        return self._o1(values, {'beta1': beta1, 'beta2': beta2, 'beta3': beta3, 'beta4': beta4, 'eta12': eta12, 'eta34': eta34, 'speed': _hypot(vx, vy), 'heading_error': heading, 'beta_spread': worst})


cdef class K8bb5e1191b62a592:
    """The kernel of ``warp`` (shape 8bb5e1191b62a592)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7, _k8, _k9, _k10, _k11, _k12, _k13, _k14, _k15, _k16, _k17, _k18

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._k8 = constants[8]
        self._k9 = constants[9]
        self._k10 = constants[10]
        self._k11 = constants[11]
        self._k12 = constants[12]
        self._k13 = constants[13]
        self._k14 = constants[14]
        self._k15 = constants[15]
        self._k16 = constants[16]
        self._k17 = constants[17]
        self._k18 = constants[18]

    def warp(self, double s, double ts, double td, double total):
        cdef double ddtau, dtau, sdr, si, sr, sx, tau, x2
        if s < ts:
            sx = s / ts
            x2 = sx * sx
            si = x2 * x2 * (self._k0 - self._k1 * sx + x2)
            sr = x2 * sx * (self._k2 - self._k3 * sx + self._k4 * x2)
            sdr = self._k5 * x2 * _pypow(self._k6 - sx, 2)
            tau, dtau, ddtau = (ts * si, sr, sdr / ts)
        elif s > total - td:
            sx = (total - s) / td
            x2 = sx * sx
            si = x2 * x2 * (self._k7 - self._k8 * sx + x2)
            sr = x2 * sx * (self._k9 - self._k10 * sx + self._k11 * x2)
            sdr = self._k12 * x2 * _pypow(self._k13 - sx, 2)
            tau, dtau, ddtau = (total - self._k14 * ts - self._k15 * td - td * si, sr, -sdr / td)
        else:
            tau, dtau, ddtau = (s - self._k16 * ts, self._k17, self._k18)
        return (tau, dtau, ddtau)


cdef class K940bea56d43588eb:
    """The kernel of ``values`` (shape 940bea56d43588eb)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7, _k8, _k9, _k10, _k11, _k12, _k13, _k14, _k15, _k16, _k17, _k18, _k19, _k20, _k21, _k22, _k23, _k24, _k25, _k26, _k27, _k28, _k29, _k30, _k31, _k32, _k33, _k34, _k35, _k36, _k37, _k38, _k39, _k40, _k41, _k42, _k43, _k44, _k45
    cdef object _o0, _o1, _o2, _o3, _o4

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._k8 = constants[8]
        self._k9 = constants[9]
        self._k10 = constants[10]
        self._k11 = constants[11]
        self._k12 = constants[12]
        self._k13 = constants[13]
        self._k14 = constants[14]
        self._k15 = constants[15]
        self._k16 = constants[16]
        self._k17 = constants[17]
        self._k18 = constants[18]
        self._k19 = constants[19]
        self._k20 = constants[20]
        self._k21 = constants[21]
        self._k22 = constants[22]
        self._k23 = constants[23]
        self._k24 = constants[24]
        self._k25 = constants[25]
        self._k26 = constants[26]
        self._k27 = constants[27]
        self._k28 = constants[28]
        self._k29 = constants[29]
        self._k30 = constants[30]
        self._k31 = constants[31]
        self._k32 = constants[32]
        self._k33 = constants[33]
        self._k34 = constants[34]
        self._k35 = constants[35]
        self._k36 = constants[36]
        self._k37 = constants[37]
        self._k38 = constants[38]
        self._k39 = constants[39]
        self._k40 = constants[40]
        self._k41 = constants[41]
        self._k42 = constants[42]
        self._k43 = constants[43]
        self._k44 = constants[44]
        self._k45 = constants[45]
        self._o0 = objects[0]
        self._o1 = objects[1]
        self._o2 = objects[2]
        self._o3 = objects[3]
        self._o4 = objects[4]

    def values(self, double t, double at):
        cdef double c0, c1, c2, c3, c4, c5, d, dd, ddd, dddx, dddy, ddtau, ddth, ddu, ddx, ddy, den, dtau, dth, du, du2, dx, dy, end, h, k2, k3, k4, l3, l4, m4, near, num, raw, s, sdr, shift, si, sr, sx, t0, tau, td, total, ts, u, u1, u2, width, x2
        i = self._o4(self._o3, t) - 1
        if i < 0:
            held = self._o0
        else:
            t0, total, ts, td, taus, last, cruise, table = self._o2[i]
            s = t - t0
            held = self._o1[i] if s >= total else None
        if held is None:
            if s < ts:
                sx = s / ts
                x2 = sx * sx
                si = x2 * x2 * (self._k0 - self._k1 * sx + x2)
                sr = x2 * sx * (self._k2 - self._k3 * sx + self._k4 * x2)
                sdr = self._k5 * x2 * _pypow(self._k6 - sx, 2)
                tau, dtau, ddtau = (ts * si, sr, sdr / ts)
            elif s > total - td:
                sx = (total - s) / td
                x2 = sx * sx
                si = x2 * x2 * (self._k7 - self._k8 * sx + x2)
                sr = x2 * sx * (self._k9 - self._k10 * sx + self._k11 * x2)
                sdr = self._k12 * x2 * _pypow(self._k13 - sx, 2)
                tau, dtau, ddtau = (total - self._k14 * ts - self._k15 * td - td * si, sr, -sdr / td)
            else:
                tau, dtau, ddtau = (s - self._k16 * ts, self._k17, self._k18)
            k = self._o4(taus, tau) - 1
            if last < k:
                k = last
            width = taus[k + 1] - taus[k]
            s = (tau - taus[k]) / width
            c0, c1, c2, c3, c4, c5, k2, k3, k4, l3, l4, _ = cruise[k]
            u = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
            u1 = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
            u2 = k2 + s * (l3 + s * (l4 + s * 20 * c5))
            u1 = u1 / width
            u2 = u2 / (width * width)
            du = u1 * dtau
            ddu = u2 * dtau * dtau + u1 * ddtau
        if held is not None:
            x, y, th, vx, vy, w = (held[0], held[1], held[2], held[3], held[4], held[5])
        else:
            knots, end, last, hx, hy, hd, tangent, unwrap, shift = table
            u = self._k19 if self._k20 > u else end if end < u else u
            j = self._o4(knots, u) - 1
            if last < j:
                j = last
            s = u - knots[j]
            c0, c1, c2, c3, c4, c5, k2, k3, k4, l3, l4, _ = hx[j]
            x = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
            dx = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
            ddx = k2 + s * (l3 + s * (l4 + s * 20 * c5))
            c0, c1, c2, c3, c4, c5, k2, k3, k4, l3, l4, _ = hy[j]
            y = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
            dy = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
            ddy = k2 + s * (l3 + s * (l4 + s * 20 * c5))
            c0, c1, c2, c3, c4, c5, k2, k3, k4, l3, l4, _ = hd[j]
            d = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
            dd = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
            ddd = k2 + s * (l3 + s * (l4 + s * 20 * c5))
            if not tangent:
                th, dth = (d, dd)
            else:
                h = knots[j + 1] - knots[j]
                sample = int(s / h * 15 + self._k21)
                near = unwrap[j][15 if 15 < sample else sample]
                raw = _atan2(dy, dx)
                th = raw + self._k22 * round((near - raw) / self._k23) + d + shift
                dth = (dx * ddy - dy * ddx) / (dx * dx + dy * dy) + dd
            vx, vy, w = (dx * du, dy * du, dth * du)
        i = self._o4(self._o3, at) - 1
        if i < 0:
            held = self._o0
        else:
            t0, total, ts, td, taus, last, cruise, table = self._o2[i]
            s = at - t0
            held = self._o1[i] if s >= total else None
        if held is None:
            if s < ts:
                sx = s / ts
                x2 = sx * sx
                si = x2 * x2 * (self._k24 - self._k25 * sx + x2)
                sr = x2 * sx * (self._k26 - self._k27 * sx + self._k28 * x2)
                sdr = self._k29 * x2 * _pypow(self._k30 - sx, 2)
                tau, dtau, ddtau = (ts * si, sr, sdr / ts)
            elif s > total - td:
                sx = (total - s) / td
                x2 = sx * sx
                si = x2 * x2 * (self._k31 - self._k32 * sx + x2)
                sr = x2 * sx * (self._k33 - self._k34 * sx + self._k35 * x2)
                sdr = self._k36 * x2 * _pypow(self._k37 - sx, 2)
                tau, dtau, ddtau = (total - self._k38 * ts - self._k39 * td - td * si, sr, -sdr / td)
            else:
                tau, dtau, ddtau = (s - self._k40 * ts, self._k41, self._k42)
            k = self._o4(taus, tau) - 1
            if last < k:
                k = last
            width = taus[k + 1] - taus[k]
            s = (tau - taus[k]) / width
            c0, c1, c2, c3, c4, c5, k2, k3, k4, l3, l4, _ = cruise[k]
            u = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
            u1 = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
            u2 = k2 + s * (l3 + s * (l4 + s * 20 * c5))
            u1 = u1 / width
            u2 = u2 / (width * width)
            du = u1 * dtau
            ddu = u2 * dtau * dtau + u1 * ddtau
        if held is not None:
            ax, ay, aw = (held[6], held[7], held[8])
        else:
            knots, end, last, hx, hy, hd, tangent, unwrap, shift = table
            u = self._k43 if self._k44 > u else end if end < u else u
            j = self._o4(knots, u) - 1
            if last < j:
                j = last
            s = u - knots[j]
            _, c1, _, _, _, c5, k2, k3, k4, l3, l4, m4 = hx[j]
            dx = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
            ddx = k2 + s * (l3 + s * (l4 + s * 20 * c5))
            dddx = l3 + s * (m4 + s * 60 * c5)
            _, c1, _, _, _, c5, k2, k3, k4, l3, l4, m4 = hy[j]
            dy = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
            ddy = k2 + s * (l3 + s * (l4 + s * 20 * c5))
            dddy = l3 + s * (m4 + s * 60 * c5)
            _, c1, _, _, _, c5, k2, k3, k4, l3, l4, m4 = hd[j]
            dd = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
            ddd = k2 + s * (l3 + s * (l4 + s * 20 * c5))
            _ = l3 + s * (m4 + s * 60 * c5)
            if not tangent:
                dth, ddth = (dd, ddd)
            else:
                den = dx * dx + dy * dy
                num = dx * ddy - dy * ddx
                dth = num / den + dd
                ddth = ((dx * dddy - dy * dddx) * den - num * self._k45 * (dx * ddx + dy * ddy)) / (den * den) + ddd
            du2 = du * du
            ax, ay, aw = (ddx * du2 + dx * ddu, ddy * du2 + dy * ddu, ddth * du2 + dth * ddu)
        return (x, y, th, vx, vy, w, ax, ay, aw)


cdef class K980190d037b8a781:
    """The kernel of ``smootherstep`` (shape 980190d037b8a781)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]

    def smootherstep(self, double sx):
        cdef double sdr, si, sr, x2
        x2 = sx * sx
        si = x2 * x2 * (self._k0 - self._k1 * sx + x2)
        sr = x2 * sx * (self._k2 - self._k3 * sx + self._k4 * x2)
        sdr = self._k5 * x2 * _pypow(self._k6 - sx, 2)
        return (si, sr, sdr)


cdef class K9a3c25128699c5e2:
    """The kernel of ``law`` (shape 9a3c25128699c5e2)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7, _k8, _k9, _k10, _k11, _k12, _k13, _k14, _k15, _k16, _k17, _k18, _k19, _k20, _k21, _k22, _k23, _k24, _k25, _k26, _k27, _k28, _k29, _k30, _k31, _k32, _k33, _k34, _k35, _k36, _k37, _k38, _k39, _k40, _k41, _k42, _k43, _k44, _k45, _k46, _k47, _k48, _k49, _k50, _k51, _k52, _k53, _k54, _k55, _k56
    cdef object _o0, _o1, _o2

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._k8 = constants[8]
        self._k9 = constants[9]
        self._k10 = constants[10]
        self._k11 = constants[11]
        self._k12 = constants[12]
        self._k13 = constants[13]
        self._k14 = constants[14]
        self._k15 = constants[15]
        self._k16 = constants[16]
        self._k17 = constants[17]
        self._k18 = constants[18]
        self._k19 = constants[19]
        self._k20 = constants[20]
        self._k21 = constants[21]
        self._k22 = constants[22]
        self._k23 = constants[23]
        self._k24 = constants[24]
        self._k25 = constants[25]
        self._k26 = constants[26]
        self._k27 = constants[27]
        self._k28 = constants[28]
        self._k29 = constants[29]
        self._k30 = constants[30]
        self._k31 = constants[31]
        self._k32 = constants[32]
        self._k33 = constants[33]
        self._k34 = constants[34]
        self._k35 = constants[35]
        self._k36 = constants[36]
        self._k37 = constants[37]
        self._k38 = constants[38]
        self._k39 = constants[39]
        self._k40 = constants[40]
        self._k41 = constants[41]
        self._k42 = constants[42]
        self._k43 = constants[43]
        self._k44 = constants[44]
        self._k45 = constants[45]
        self._k46 = constants[46]
        self._k47 = constants[47]
        self._k48 = constants[48]
        self._k49 = constants[49]
        self._k50 = constants[50]
        self._k51 = constants[51]
        self._k52 = constants[52]
        self._k53 = constants[53]
        self._k54 = constants[54]
        self._k55 = constants[55]
        self._k56 = constants[56]
        self._o0 = objects[0]
        self._o1 = objects[1]
        self._o2 = objects[2]

    def law(self, t, measurement, reference, memory):
        cdef double a0, a1, a2, aw, ax, ay, b0, b1, b2, c, c1, c2, cos12, d1, d2, det, dx, dy, e0, e1, e2, e3, e4, e5, eta, ft, fx, fy, g0, g1, g2, ga, gb, gr, k, k1, k2, kt, kx, ky, minor, n00, n01, n10, n11, n20, n21, norm2, nu, om, r0, r1, r2, rate, rate0, rate1, rb, s, s1, s2, scale, sq, t0, t1, t2, theta, ux, uy, v, v0, v1, vx, vy, w, x, x1, x2, y, y1, y2, z1, z2
        values, reference = (measurement.values, reference.values)
        b1, b2 = (values[5], values[6])
        x1, y1, x2, y2 = (self._k0, self._k1, self._k2, self._k3)
        c1, s1, c2, s2 = (_cos(b1), _sin(b1), _cos(b2), _sin(b2))
        k1 = x1 * c1 + y1 * s1
        k2 = x2 * c2 + y2 * s2
        g0, g1, g2 = (k1 * c2 - k2 * c1, k1 * s2 - k2 * s1, s1 * c2 - c1 * s2)
        d1 = y1 * c1 - x1 * s1
        d2 = y2 * c2 - x2 * s2
        cos12 = c1 * c2 + s1 * s2
        n00, n01 = (d1 * c2 + k2 * s1, -k1 * s2 - d2 * c1)
        n10, n11 = (d1 * s2 - k2 * c1, k1 * c2 - d2 * s1)
        n20, n21 = (cos12, -cos12)
        theta, vx, vy, w = (values[2], values[7], values[8], values[9])
        c, s = (_cos(theta), _sin(theta))
        v0, v1 = (c * vx - s * vy, s * vx + c * vy)
        norm2 = g0 * g0 + g1 * g1 + g2 * g2
        eta = (vx * g0 + vy * g1 + w * g2) / norm2 if norm2 > self._k4 else self._k5
        e0 = reference[0] - values[0]
        e1 = reference[1] - values[1]
        e2 = _pymod(reference[2] - values[2], self._k6)
        e2 = e2 - self._k7 if e2 > self._k8 else e2
        e3 = reference[3] - v0
        e4 = reference[4] - v1
        e5 = reference[5] - w
        kx = self._k9 * e0 + self._k10 * e1 + self._k11 * e2 + self._k12 * e3 + self._k13 * e4 + self._k14 * e5
        ky = self._k15 * e0 + self._k16 * e1 + self._k17 * e2 + self._k18 * e3 + self._k19 * e4 + self._k20 * e5
        kt = self._k21 * e0 + self._k22 * e1 + self._k23 * e2 + self._k24 * e3 + self._k25 * e4 + self._k26 * e5
        fx, fy, ft = (reference[6] + kx, reference[7] + ky, reference[8] + kt)
        k = g2 * eta * eta
        r0, r1, r2 = (c * fx + s * fy + k * g1, -s * fx + c * fy - k * g0, ft)
        a0, a1, a2 = (n00 * eta, n10 * eta, n20 * eta)
        b0, b1, b2 = (n01 * eta, n11 * eta, n21 * eta)
        minor, gb, ga = (a1 * b2 - a2 * b1, g1 * b2 - g2 * b1, g1 * a2 - g2 * a1)
        det = g0 * minor - a0 * gb + b0 * ga
        scale = _sqrt(norm2) * _hypot(a0, a1, a2) * _hypot(b0, b1, b2)
        singular = not scale > self._k27 or abs(det) <= self._k55 * scale
        if singular:
            nu, z1, z2 = self._o2(((g0, a0, b0), (g1, a1, b1), (g2, a2, b2)), (r0, r1, r2))
        else:
            rb, gr = (r1 * b2 - r2 * b1, g1 * r2 - g2 * r1)
            nu = (r0 * minor - a0 * rb + b0 * (r1 * a2 - r2 * a1)) / det
            z1 = (g0 * rb - r0 * gb + b0 * gr) / det
            z2 = (g0 * (a1 * r2 - a2 * r1) - a0 * gr + r0 * ga) / det
        t0, t1, t2 = (g0 * nu + a0 * z1 + b0 * z2, g1 * nu + a1 * z1 + b1 * z2, g2 * nu + a2 * z1 + b2 * z2)
        om, ax, ay, aw = (w, t0, t1, t2)
        x, y = (self._k28, self._k29)
        ux, uy = (vx - om * y, vy + om * x)
        dx, dy = (ax - aw * y, ay + aw * x)
        sq = ux * ux + uy * uy
        rate = self._k30 if sq <= self._k56 else (ux * dy - uy * dx) / sq
        rate0 = rate
        x, y = (self._k31, self._k32)
        ux, uy = (vx - om * y, vy + om * x)
        dx, dy = (ax - aw * y, ay + aw * x)
        sq = ux * ux + uy * uy
        rate = self._k33 if sq <= self._k56 else (ux * dy - uy * dx) / sq
        rate1 = rate
        v = (self._k34 * e0 + self._k35 * e1 + self._k36 * e2 + self._k37 * e3 + self._k38 * e4 + self._k39 * e5) * e0 + (self._k40 * e1 + self._k41 * e2 + self._k42 * e3 + self._k43 * e4 + self._k44 * e5) * e1 + (self._k45 * e2 + self._k46 * e3 + self._k47 * e4 + self._k48 * e5) * e2 + (self._k49 * e3 + self._k50 * e4 + self._k51 * e5) * e3 + (self._k52 * e4 + self._k53 * e5) * e4 + self._k54 * e5 * e5
        return self._o0((t0, t1, t2), [rate0, rate1, z1, z2], [e0, e1, e2, e3, e4, e5], nu, (z1, z2), singular, True, (3, 4), eta, v)


cdef class Ka26ef287034f71aa:
    """The kernel of ``guard`` (shape a26ef287034f71aa)."""
    cdef double _k0, _k1, _k2

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]

    def guard(self, v):
        return abs(v['eta12']) >= self._k0 and abs(v['beta1']) < self._k1 and (abs(v['beta2']) < self._k2)


cdef class Ka496eb3ac3f483fc:
    """The kernel of ``guard`` (shape a496eb3ac3f483fc)."""
    cdef double _k0, _k1, _k2, _k3

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]

    def guard(self, v):
        return (abs(v['beta3']) >= self._k0 or abs(v['beta4']) >= self._k1) and abs(v['beta1']) < self._k2 and (abs(v['beta2']) < self._k3)


cdef class Ka4bfce894eda6fb8:
    """The kernel of ``law`` (shape a4bfce894eda6fb8)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7, _k8, _k9, _k10, _k11, _k12, _k13, _k14, _k15, _k16, _k17, _k18, _k19, _k20, _k21, _k22, _k23, _k24, _k25, _k26, _k27, _k28, _k29, _k30, _k31, _k32, _k33, _k34, _k35, _k36, _k37, _k38, _k39, _k40, _k41, _k42, _k43, _k44, _k45, _k46, _k47, _k48, _k49, _k50, _k51, _k52, _k53, _k54, _k55, _k56
    cdef object _o0, _o1, _o2

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._k8 = constants[8]
        self._k9 = constants[9]
        self._k10 = constants[10]
        self._k11 = constants[11]
        self._k12 = constants[12]
        self._k13 = constants[13]
        self._k14 = constants[14]
        self._k15 = constants[15]
        self._k16 = constants[16]
        self._k17 = constants[17]
        self._k18 = constants[18]
        self._k19 = constants[19]
        self._k20 = constants[20]
        self._k21 = constants[21]
        self._k22 = constants[22]
        self._k23 = constants[23]
        self._k24 = constants[24]
        self._k25 = constants[25]
        self._k26 = constants[26]
        self._k27 = constants[27]
        self._k28 = constants[28]
        self._k29 = constants[29]
        self._k30 = constants[30]
        self._k31 = constants[31]
        self._k32 = constants[32]
        self._k33 = constants[33]
        self._k34 = constants[34]
        self._k35 = constants[35]
        self._k36 = constants[36]
        self._k37 = constants[37]
        self._k38 = constants[38]
        self._k39 = constants[39]
        self._k40 = constants[40]
        self._k41 = constants[41]
        self._k42 = constants[42]
        self._k43 = constants[43]
        self._k44 = constants[44]
        self._k45 = constants[45]
        self._k46 = constants[46]
        self._k47 = constants[47]
        self._k48 = constants[48]
        self._k49 = constants[49]
        self._k50 = constants[50]
        self._k51 = constants[51]
        self._k52 = constants[52]
        self._k53 = constants[53]
        self._k54 = constants[54]
        self._k55 = constants[55]
        self._k56 = constants[56]
        self._o0 = objects[0]
        self._o1 = objects[1]
        self._o2 = objects[2]

    def law(self, t, measurement, reference, memory):
        cdef double a0, a1, a2, aw, ax, ay, b0, b1, b2, c, c1, c2, cos12, d1, d2, det, dx, dy, e0, e1, e2, e3, e4, e5, eta, ft, fx, fy, g0, g1, g2, ga, gb, gr, k, k1, k2, kt, kx, ky, minor, n00, n01, n10, n11, n20, n21, norm2, nu, om, r0, r1, r2, rate, rate2, rate3, rb, s, s1, s2, scale, sq, t0, t1, t2, theta, ux, uy, v, v0, v1, vx, vy, w, x, x1, x2, y, y1, y2, z1, z2
        values, reference = (measurement.values, reference.values)
        b1, b2 = (values[3], values[4])
        x1, y1, x2, y2 = (self._k0, self._k1, self._k2, self._k3)
        c1, s1, c2, s2 = (_cos(b1), _sin(b1), _cos(b2), _sin(b2))
        k1 = x1 * c1 + y1 * s1
        k2 = x2 * c2 + y2 * s2
        g0, g1, g2 = (k1 * c2 - k2 * c1, k1 * s2 - k2 * s1, s1 * c2 - c1 * s2)
        d1 = y1 * c1 - x1 * s1
        d2 = y2 * c2 - x2 * s2
        cos12 = c1 * c2 + s1 * s2
        n00, n01 = (d1 * c2 + k2 * s1, -k1 * s2 - d2 * c1)
        n10, n11 = (d1 * s2 - k2 * c1, k1 * c2 - d2 * s1)
        n20, n21 = (cos12, -cos12)
        theta, vx, vy, w = (values[2], values[7], values[8], values[9])
        c, s = (_cos(theta), _sin(theta))
        v0, v1 = (c * vx - s * vy, s * vx + c * vy)
        norm2 = g0 * g0 + g1 * g1 + g2 * g2
        eta = (vx * g0 + vy * g1 + w * g2) / norm2 if norm2 > self._k4 else self._k5
        e0 = reference[0] - values[0]
        e1 = reference[1] - values[1]
        e2 = _pymod(reference[2] - values[2], self._k6)
        e2 = e2 - self._k7 if e2 > self._k8 else e2
        e3 = reference[3] - v0
        e4 = reference[4] - v1
        e5 = reference[5] - w
        kx = self._k9 * e0 + self._k10 * e1 + self._k11 * e2 + self._k12 * e3 + self._k13 * e4 + self._k14 * e5
        ky = self._k15 * e0 + self._k16 * e1 + self._k17 * e2 + self._k18 * e3 + self._k19 * e4 + self._k20 * e5
        kt = self._k21 * e0 + self._k22 * e1 + self._k23 * e2 + self._k24 * e3 + self._k25 * e4 + self._k26 * e5
        fx, fy, ft = (reference[6] + kx, reference[7] + ky, reference[8] + kt)
        k = g2 * eta * eta
        r0, r1, r2 = (c * fx + s * fy + k * g1, -s * fx + c * fy - k * g0, ft)
        a0, a1, a2 = (n00 * eta, n10 * eta, n20 * eta)
        b0, b1, b2 = (n01 * eta, n11 * eta, n21 * eta)
        minor, gb, ga = (a1 * b2 - a2 * b1, g1 * b2 - g2 * b1, g1 * a2 - g2 * a1)
        det = g0 * minor - a0 * gb + b0 * ga
        scale = _sqrt(norm2) * _hypot(a0, a1, a2) * _hypot(b0, b1, b2)
        singular = not scale > self._k27 or abs(det) <= self._k55 * scale
        if singular:
            nu, z1, z2 = self._o2(((g0, a0, b0), (g1, a1, b1), (g2, a2, b2)), (r0, r1, r2))
        else:
            rb, gr = (r1 * b2 - r2 * b1, g1 * r2 - g2 * r1)
            nu = (r0 * minor - a0 * rb + b0 * (r1 * a2 - r2 * a1)) / det
            z1 = (g0 * rb - r0 * gb + b0 * gr) / det
            z2 = (g0 * (a1 * r2 - a2 * r1) - a0 * gr + r0 * ga) / det
        t0, t1, t2 = (g0 * nu + a0 * z1 + b0 * z2, g1 * nu + a1 * z1 + b1 * z2, g2 * nu + a2 * z1 + b2 * z2)
        om, ax, ay, aw = (w, t0, t1, t2)
        x, y = (self._k28, self._k29)
        ux, uy = (vx - om * y, vy + om * x)
        dx, dy = (ax - aw * y, ay + aw * x)
        sq = ux * ux + uy * uy
        rate = self._k30 if sq <= self._k56 else (ux * dy - uy * dx) / sq
        rate2 = rate
        x, y = (self._k31, self._k32)
        ux, uy = (vx - om * y, vy + om * x)
        dx, dy = (ax - aw * y, ay + aw * x)
        sq = ux * ux + uy * uy
        rate = self._k33 if sq <= self._k56 else (ux * dy - uy * dx) / sq
        rate3 = rate
        v = (self._k34 * e0 + self._k35 * e1 + self._k36 * e2 + self._k37 * e3 + self._k38 * e4 + self._k39 * e5) * e0 + (self._k40 * e1 + self._k41 * e2 + self._k42 * e3 + self._k43 * e4 + self._k44 * e5) * e1 + (self._k45 * e2 + self._k46 * e3 + self._k47 * e4 + self._k48 * e5) * e2 + (self._k49 * e3 + self._k50 * e4 + self._k51 * e5) * e3 + (self._k52 * e4 + self._k53 * e5) * e4 + self._k54 * e5 * e5
        return self._o0((t0, t1, t2), [z1, z2, rate2, rate3], [e0, e1, e2, e3, e4, e5], nu, (z1, z2), singular, True, (1, 2), eta, v)


cdef class Kab65b915a74b2937:
    """The kernel of ``slopes`` (shape ab65b915a74b2937)."""

    def __init__(self, constants, objects):
        pass

    def slopes(self, h, double s):
        cdef double c1, c5, d1, d2, d3, k2, k3, k4, l3, l4, m4
        _, c1, _, _, _, c5, k2, k3, k4, l3, l4, m4 = h
        d1 = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
        d2 = k2 + s * (l3 + s * (l4 + s * 20 * c5))
        d3 = l3 + s * (m4 + s * 60 * c5)
        return (d1, d2, d3)


cdef class Kade48927daad3ccb:
    """The kernel of ``path_motion`` (shape ade48927daad3ccb)."""
    cdef double _k0, _k1, _k2, _k3, _k4
    cdef object _o0

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._o0 = objects[0]

    def path_motion(self, table, double u):
        cdef double c0, c1, c2, c3, c4, c5, d, dd, ddd, ddx, ddy, dth, dx, dy, end, h, k2, k3, k4, l3, l4, near, raw, s, shift, x, y
        knots, end, last, hx, hy, hd, tangent, unwrap, shift = table
        u = self._k0 if self._k1 > u else end if end < u else u
        j = self._o0(knots, u) - 1
        if last < j:
            j = last
        s = u - knots[j]
        c0, c1, c2, c3, c4, c5, k2, k3, k4, l3, l4, _ = hx[j]
        x = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
        dx = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
        ddx = k2 + s * (l3 + s * (l4 + s * 20 * c5))
        c0, c1, c2, c3, c4, c5, k2, k3, k4, l3, l4, _ = hy[j]
        y = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
        dy = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
        ddy = k2 + s * (l3 + s * (l4 + s * 20 * c5))
        c0, c1, c2, c3, c4, c5, k2, k3, k4, l3, l4, _ = hd[j]
        d = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
        dd = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
        ddd = k2 + s * (l3 + s * (l4 + s * 20 * c5))
        if not tangent:
            th, dth = (d, dd)
        else:
            h = knots[j + 1] - knots[j]
            sample = int(s / h * 15 + self._k2)
            near = unwrap[j][15 if 15 < sample else sample]
            raw = _atan2(dy, dx)
            th = raw + self._k3 * round((near - raw) / self._k4) + d + shift
            dth = (dx * ddy - dy * ddx) / (dx * dx + dy * dy) + dd
        return (x, y, th, dx, dy, dth)


cdef class Kb06159b126f4ba87:
    """The kernel of ``holonomic_values`` (shape b06159b126f4ba87)."""

    def __init__(self, constants, objects):
        pass

    def holonomic_values(self, robot, theta, twist, accel, speed_floor):
        cdef double aw, ft, fx, fy, vx, vy, w
        vx, vy, w = twist
        fx, fy, ft = accel
        c, s = (math.cos(theta), math.sin(theta))
        ax = c * fx + s * fy + w * vy
        ay = -s * fx + c * fy - w * vx
        aw = ft
        floor = speed_floor * speed_floor
        rates = []
        for x, y in zip(robot.xs, robot.ys):
            ux, uy = (vx - w * y, vy + w * x)
            dx, dy = (ax - aw * y, ay + aw * x)
            rate = (ux * dy - uy * dx) / (ux * ux + uy * uy + floor)
            rates.append(rate)
        return ((ax, ay, aw), rates)


cdef class Kb148de16bfdbb8b0:
    """The kernel of ``wheel_angle_rate_values`` (shape b148de16bfdbb8b0)."""
    cdef double _k0, _k1

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]

    def wheel_angle_rate_values(self, twist, twist_rate, xs, ys):
        cdef double aw, ax, ay, om, vx, vy
        vx, vy, om = twist
        ax, ay, aw = twist_rate
        rates = []
        for x, y in zip(xs, ys):
            ux, uy = (vx - om * y, vy + om * x)
            dx, dy = (ax - aw * y, ay + aw * x)
            sq = ux * ux + uy * uy
            rate = self._k0 if sq <= self._k1 else (ux * dy - uy * dx) / sq
            rates.append(rate)
        return rates


cdef class Kce8bad9b7f3a80c6:
    """The kernel of ``first`` (shape ce8bad9b7f3a80c6)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6
    cdef object _o0

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._o0 = objects[0]

    def first(self, v, labels):
        if self._o0 in labels:
            return 0
        t0 = abs(v['heading_error']) < self._k0
        if t0 and abs(v['eta12']) >= self._k1 and (abs(v['beta1']) < self._k2) and (abs(v['beta2']) < self._k3):
            return 1
        if t0 and abs(v['eta34']) >= self._k4 and (abs(v['beta3']) < self._k5) and (abs(v['beta4']) < self._k6):
            return 2
        if t0:
            return 3
        return -1


cdef class Kd0683ee526f35d32:
    """The kernel of ``guard`` (shape d0683ee526f35d32)."""
    cdef double _k0, _k1, _k2, _k3

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]

    def guard(self, v):
        return (abs(v['beta1']) >= self._k0 or abs(v['beta2']) >= self._k1) and abs(v['beta3']) < self._k2 and (abs(v['beta4']) < self._k3)


cdef class Kd8970abef9f5b9be:
    """The kernel of ``_spread4`` (shape d8970abef9f5b9be)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7, _k8, _k9, _k10, _k11, _k12

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._k8 = constants[8]
        self._k9 = constants[9]
        self._k10 = constants[10]
        self._k11 = constants[11]
        self._k12 = constants[12]

    def _spread4(self, m1, m2, m3, m4):
        worst = self._k0
        e = abs(m1 - m2)
        if e > self._k1:
            e = self._k2 - e
        if e > worst:
            worst = e
        e = abs(m1 - m3)
        if e > self._k3:
            e = self._k4 - e
        if e > worst:
            worst = e
        e = abs(m1 - m4)
        if e > self._k5:
            e = self._k6 - e
        if e > worst:
            worst = e
        e = abs(m2 - m3)
        if e > self._k7:
            e = self._k8 - e
        if e > worst:
            worst = e
        e = abs(m2 - m4)
        if e > self._k9:
            e = self._k10 - e
        if e > worst:
            worst = e
        e = abs(m3 - m4)
        if e > self._k11:
            e = self._k12 - e
        if e > worst:
            worst = e
        return worst


cdef class Ke4b35012e556848f:
    """The kernel of ``guard`` (shape e4b35012e556848f)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]

    def guard(self, v):
        return v['speed'] >= self._k0 and (abs(v['beta1']) >= self._k1 or abs(v['beta2']) >= self._k2) and (abs(v['beta3']) >= self._k3 or abs(v['beta4']) >= self._k4) and (abs(v['heading_error']) < self._k5)


cdef class Ke5073350d5fb6986:
    """The kernel of ``guard`` (shape e5073350d5fb6986)."""
    cdef double _k0, _k1, _k2

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]

    def guard(self, v):
        return abs(v['eta34']) >= self._k0 and abs(v['beta3']) < self._k1 and (abs(v['beta4']) < self._k2)


cdef class Ke7242b5167464038:
    """The kernel of ``plausible`` (shape e7242b5167464038)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5, _k6, _k7, _k8, _k9, _k10, _k11, _k12, _k13, _k14, _k15, _k16, _k17, _k18, _k19, _k20, _k21, _k22, _k23, _k24, _k25, _k26, _k27, _k28
    cdef object _o0

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._k6 = constants[6]
        self._k7 = constants[7]
        self._k8 = constants[8]
        self._k9 = constants[9]
        self._k10 = constants[10]
        self._k11 = constants[11]
        self._k12 = constants[12]
        self._k13 = constants[13]
        self._k14 = constants[14]
        self._k15 = constants[15]
        self._k16 = constants[16]
        self._k17 = constants[17]
        self._k18 = constants[18]
        self._k19 = constants[19]
        self._k20 = constants[20]
        self._k21 = constants[21]
        self._k22 = constants[22]
        self._k23 = constants[23]
        self._k24 = constants[24]
        self._k25 = constants[25]
        self._k26 = constants[26]
        self._k27 = constants[27]
        self._k28 = constants[28]
        self._o0 = objects[0]

    def plausible(self, t, values, ref_values, variables):
        cdef double r0, r1, r2, r3, r4, r5, r6, r7, r8, v0, v1, v2, v3, v4, v5, v6, v7, v8, x0, x1, x2, x3, x4, x5, x6, x7, x8, x9
        if len(values) != 10 or len(ref_values) != 9 or len(variables) != 9:
            return self._o0(t, values, ref_values, variables)
        x0, x1, x2, x3, x4, x5, x6, x7, x8, x9 = values
        r0, r1, r2, r3, r4, r5, r6, r7, r8 = ref_values
        v0, v1, v2, v3, v4, v5, v6, v7, v8 = variables.values()
        return abs(t) <= self._k0 and abs(x0) <= self._k1 and (abs(x1) <= self._k2) and (abs(x2) <= self._k3) and (abs(x3) <= self._k4) and (abs(x4) <= self._k5) and (abs(x5) <= self._k6) and (abs(x6) <= self._k7) and (abs(x7) <= self._k8) and (abs(x8) <= self._k9) and (abs(x9) <= self._k10) and (abs(r0) <= self._k11) and (abs(r1) <= self._k12) and (abs(r2) <= self._k13) and (abs(r3) <= self._k14) and (abs(r4) <= self._k15) and (abs(r5) <= self._k16) and (abs(r6) <= self._k17) and (abs(r7) <= self._k18) and (abs(r8) <= self._k19) and (abs(v0) <= self._k20) and (abs(v1) <= self._k21) and (abs(v2) <= self._k22) and (abs(v3) <= self._k23) and (abs(v4) <= self._k24) and (abs(v5) <= self._k25) and (abs(v6) <= self._k26) and (abs(v7) <= self._k27) and (abs(v8) <= self._k28)


cdef class Ke96f983a7f3b0a3e:
    """The kernel of ``first`` (shape e96f983a7f3b0a3e)."""
    cdef double _k0, _k1, _k2, _k3, _k4, _k5
    cdef object _o0

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]
        self._k4 = constants[4]
        self._k5 = constants[5]
        self._o0 = objects[0]

    def first(self, v, labels):
        if self._o0 in labels:
            return 0
        t0 = abs(v['eta12']) >= self._k0
        if t0 and abs(v['beta1']) < self._k1 and (abs(v['beta2']) < self._k2):
            return 1
        t1 = abs(v['eta34']) >= self._k3
        if t1 and abs(v['beta3']) < self._k4 and (abs(v['beta4']) < self._k5):
            return 2
        return -1


cdef class Kef9ebe1a0dd42896:
    """The kernel of ``posture_error`` (shape ef9ebe1a0dd42896)."""
    cdef double _k0, _k1, _k2

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]

    def posture_error(self, values, ref):
        cdef double c, e0, e1, e2, e3, e4, e5, s, theta, v0, v1, vx, vy, w
        theta, vx, vy, w = (values[2], values[7], values[8], values[9])
        c, s = (_cos(theta), _sin(theta))
        v0, v1 = (c * vx - s * vy, s * vx + c * vy)
        e0 = ref[0] - values[0]
        e1 = ref[1] - values[1]
        e2 = _pymod(ref[2] - values[2], self._k0)
        e2 = e2 - self._k1 if e2 > self._k2 else e2
        e3 = ref[3] - v0
        e4 = ref[4] - v1
        e5 = ref[5] - w
        return [e0, e1, e2, e3, e4, e5]


cdef class Kf092db9899a3a083:
    """The kernel of ``guard`` (shape f092db9899a3a083)."""
    cdef double _k0

    def __init__(self, constants, objects):
        self._k0 = constants[0]

    def guard(self, v):
        return v['beta_spread'] <= self._k0


cdef class Kf3e498bcdf98d147:
    """The kernel of ``guard`` (shape f3e498bcdf98d147)."""
    cdef double _k0, _k1, _k2, _k3

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._k3 = constants[3]

    def guard(self, v):
        return abs(v['heading_error']) < self._k0 and abs(v['eta34']) >= self._k1 and (abs(v['beta3']) < self._k2) and (abs(v['beta4']) < self._k3)


cdef class Kff7c2ec5435a1ed0:
    """The kernel of ``error_values`` (shape ff7c2ec5435a1ed0)."""
    cdef double _k0, _k1, _k2
    cdef object _o0, _o1, _o2

    def __init__(self, constants, objects):
        self._k0 = constants[0]
        self._k1 = constants[1]
        self._k2 = constants[2]
        self._o0 = objects[0]
        self._o1 = objects[1]
        self._o2 = objects[2]

    def error_values(self, index, pose, velocity, ref_pose, ref_velocity):
        cdef double e0, e1, e2, e3, e4, e5
        if index == self._o1:
            e0 = ref_pose[0] - pose[0]
            e1 = ref_pose[1] - pose[1]
            e2 = _pymod(ref_pose[2] - pose[2], self._k0)
            e2 = e2 - self._k1 if e2 > self._k2 else e2
            e3 = ref_velocity[0] - velocity[0]
            e4 = ref_velocity[1] - velocity[1]
            e5 = ref_velocity[2] - velocity[2]
            return [e0, e1, e2, e3, e4, e5]
        if index == self._o0:
            e0 = ref_pose[0] - pose[0]
            e1 = ref_pose[1] - pose[1]
            e2 = ref_velocity[0] - velocity[0]
            e3 = ref_velocity[1] - velocity[1]
            return [e0, e1, e2, e3]
        return self._o2(tuple(index))(pose, velocity, ref_pose, ref_velocity)


KERNELS = {
    "00a041092b5b7585": (K00a041092b5b7585, "field_velocity"),
    "0445dbaf6ec3c632": (K0445dbaf6ec3c632, "value_slopes"),
    "05f4c5ecc406e139": (K05f4c5ecc406e139, "first"),
    "061701aa39a56e2e": (K061701aa39a56e2e, "guard"),
    "08ca4f53a56588ae": (K08ca4f53a56588ae, "apply"),
    "0bebf3734e9c143b": (K0bebf3734e9c143b, "wrap_wheel_angles"),
    "0f4472735bc62195": (K0f4472735bc62195, "first"),
    "190dfedcda0b5213": (K190dfedcda0b5213, "hold"),
    "1e8bda79c41cba06": (K1e8bda79c41cba06, "guard"),
    "360b061907b43bdd": (K360b061907b43bdd, "guard"),
    "3d98644e616593b8": (K3d98644e616593b8, "apply"),
    "3e196c8e04ab440b": (K3e196c8e04ab440b, "form"),
    "52f3089c70c05d14": (K52f3089c70c05d14, "law"),
    "59e0de51e1549051": (K59e0de51e1549051, "guard"),
    "67e6879aee4fa540": (K67e6879aee4fa540, "guard"),
    "6d0bdcf9fbb7de81": (K6d0bdcf9fbb7de81, "first"),
    "6d27ec3ffcf12615": (K6d27ec3ffcf12615, "form"),
    "703f7c07475a394f": (K703f7c07475a394f, "form"),
    "7dcfef0ba671eba1": (K7dcfef0ba671eba1, "first"),
    "801585e5a8e3f680": (K801585e5a8e3f680, "guard"),
    "818089612ed2f6ae": (K818089612ed2f6ae, "path_bending"),
    "84028bca83680877": (K84028bca83680877, "sigma_terms"),
    "86e99c6451eaa07d": (K86e99c6451eaa07d, "measure"),
    "8bb5e1191b62a592": (K8bb5e1191b62a592, "warp"),
    "940bea56d43588eb": (K940bea56d43588eb, "values"),
    "980190d037b8a781": (K980190d037b8a781, "smootherstep"),
    "9a3c25128699c5e2": (K9a3c25128699c5e2, "law"),
    "a26ef287034f71aa": (Ka26ef287034f71aa, "guard"),
    "a496eb3ac3f483fc": (Ka496eb3ac3f483fc, "guard"),
    "a4bfce894eda6fb8": (Ka4bfce894eda6fb8, "law"),
    "ab65b915a74b2937": (Kab65b915a74b2937, "slopes"),
    "ade48927daad3ccb": (Kade48927daad3ccb, "path_motion"),
    "b06159b126f4ba87": (Kb06159b126f4ba87, "holonomic_values"),
    "b148de16bfdbb8b0": (Kb148de16bfdbb8b0, "wheel_angle_rate_values"),
    "ce8bad9b7f3a80c6": (Kce8bad9b7f3a80c6, "first"),
    "d0683ee526f35d32": (Kd0683ee526f35d32, "guard"),
    "d8970abef9f5b9be": (Kd8970abef9f5b9be, "_spread4"),
    "e4b35012e556848f": (Ke4b35012e556848f, "guard"),
    "e5073350d5fb6986": (Ke5073350d5fb6986, "guard"),
    "e7242b5167464038": (Ke7242b5167464038, "plausible"),
    "e96f983a7f3b0a3e": (Ke96f983a7f3b0a3e, "first"),
    "ef9ebe1a0dd42896": (Kef9ebe1a0dd42896, "posture_error"),
    "f092db9899a3a083": (Kf092db9899a3a083, "guard"),
    "f3e498bcdf98d147": (Kf3e498bcdf98d147, "guard"),
    "ff7c2ec5435a1ed0": (Kff7c2ec5435a1ed0, "error_values"),
}
