"""Every named result: equivalent forms are accepted, the common mistakes get the right feedback code."""

import pytest

from derivations.answers import Limits, check, names

# these tables are about which code an answer gets, not about time: a generous wall clock keeps them
# independent of the machine's load (the default bound is measured by ``python -m derivations.measure.check_timing``)
GENEROUS = Limits(seconds=10)

DC = "(d1*c1+d2*c2+d3*c3)"  # a = ⟨d, c⟩ at the sheet's origin
CC = "(c1^2+c2^2+c3^2)"  # ‖c‖²
DF = "(d1*(o1-c1)+d2*(o2-c2)+d3*(o3-c3))"  # ⟨d, o − c⟩ for a general origin
FF = "((o1-c1)^2+(o2-c2)^2+(o3-c3)^2)"  # ‖o − c‖²
Z = "[1, -sqrt(2), sqrt(2)-1]"
NORM_Z = "sqrt(6-2*sqrt(2))"

ACCEPTED = [  # (quantity, answer, code): each is correct; the code says whether it is in simplest form
    ("exercise1.norm_x", "sqrt(3)", "correct"),
    ("exercise1.norm_x", "3^(1/2)", "correct"),
    ("exercise1.norm_x", r"\sqrt{3}", "correct"),
    ("exercise1.norm_x", "sqrt(2+1)", "correct_unsimplified"),
    ("exercise1.norm_y", "√3", "correct"),
    ("exercise1.norm_y", "sqrt(1+1+1)", "correct_unsimplified"),
    ("exercise1.inner_xy", "1+sqrt(2)", "correct"),
    ("exercise1.inner_xy", "sqrt(2) + 1", "correct"),
    ("exercise1.inner_xy", "sqrt(2)*1 + 1*1 + 0*1", "correct_unsimplified"),
    ("exercise1.cos_angle", "(1+sqrt(2))/3", "correct"),
    ("exercise1.cos_angle", "(sqrt(2)+1)/3", "correct"),
    ("exercise1.cos_angle", "1/3 + sqrt(2)/3", "correct"),
    ("exercise1.cos_angle", r"\frac{1+\sqrt{2}}{3}", "correct"),
    ("exercise1.cos_angle", "1/(3*(sqrt(2)-1))", "correct_unsimplified"),
    ("exercise1.cos_angle", "(1+sqrt(2))/(sqrt(3)*sqrt(3))", "correct_unsimplified"),
    ("exercise1.cos_angle", "(2+2sqrt(2))/6", "correct_unsimplified"),
    ("exercise1.angle", "acos((1+sqrt(2))/3)", "correct"),
    ("exercise1.angle", "arccos((sqrt(2)+1)/3)", "correct"),
    ("exercise1.angle", r"\arccos\left(\frac{1+\sqrt{2}}{3}\right)", "correct"),
    ("exercise1.angle", "pi/2 - asin((1+sqrt(2))/3)", "correct"),
    ("exercise1.angle", "acos(1/(3*(sqrt(2)-1)))", "correct_unsimplified"),
    ("exercise1.z", Z, "correct"),
    ("exercise1.z", "[1, -sqrt(2), -1+sqrt(2)]^T", "correct"),
    ("exercise1.z", r"\begin{bmatrix}1\\-\sqrt{2}\\\sqrt{2}-1\end{bmatrix}", "correct"),
    ("exercise1.z", r"\begin{bmatrix}1 & -\sqrt{2} & \sqrt{2}-1\end{bmatrix}^T", "correct"),
    ("exercise1.norm_z", NORM_Z, "correct"),
    ("exercise1.norm_z", "(6-2*sqrt(2))^(1/2)", "correct"),
    ("exercise1.norm_z", "sqrt(2)*sqrt(3-sqrt(2))", "correct"),
    ("exercise1.norm_z", "sqrt(1+2+2+1-2*sqrt(2))", "correct_unsimplified"),
    ("exercise1.z_hat", f"{Z}/{NORM_Z}", "correct"),
    ("exercise1.z_hat", f"1/{NORM_Z} * {Z}", "correct"),
    ("exercise1.z_hat", f"{Z}*{NORM_Z}/(6-2*sqrt(2))", "correct"),
    ("exercise1.z_hat", r"\frac{1}{\sqrt{6-2\sqrt{2}}}\begin{bmatrix}1\\-\sqrt{2}\\\sqrt{2}-1\end{bmatrix}", "correct"),
    ("exercise1.u", f"[0, 1-sqrt(2), 2]/{NORM_Z}", "correct"),
    ("exercise1.u", f"1/{NORM_Z}*[0, 1-sqrt(2), 2]", "correct"),
    ("exercise1.u", f"[[1,1,1],[2,2,1],[-1,-3,-3]]*{Z}/{NORM_Z}", "correct"),
    ("exercise1.u", f"[0, 2-2sqrt(2), 4]/(2{NORM_Z})", "correct_unsimplified"),
    ("exercise2.sphere_vector_form", "(x-c1)^2+(y-c2)^2+(z-c3)^2-r^2", "correct"),
    ("exercise2.sphere_vector_form", "x^2+y^2+z^2 - 2*(c1*x+c2*y+c3*z) + c1^2+c2^2+c3^2 - r^2", "correct"),
    ("exercise2.sphere_vector_form", "(x-c1)^2+(y-c2)^2+(z-c3)^2 = r^2", "correct"),
    ("exercise2.sphere_vector_form", "r^2 = (x-c1)^2+(y-c2)^2+(z-c3)^2", "correct"),
    ("exercise2.ray_substituted", "(t*d1-c1)^2+(t*d2-c2)^2+(t*d3-c3)^2-r^2", "correct"),
    ("exercise2.ray_substituted", "(o1+t d1-c1)^2+(o2+t d2-c2)^2+(o3+t d3-c3)^2-r^2", "correct"),
    ("exercise2.ray_substituted", "(t*d1-c1)^2+(t*d2-c2)^2+(t*d3-c3)^2 = r^2", "correct"),
    ("exercise2.quadratic", f"t^2 - 2*{DC}*t + {CC} - r^2", "correct"),
    ("exercise2.quadratic", f"t^2*(d1^2+d2^2+d3^2) - 2*{DC}*t + {CC} - r^2", "correct"),
    ("exercise2.quadratic", f"t^2 - 2*{DC}*t + {CC} - r^2 = 0", "correct"),
    ("exercise2.quadratic", f"t^2 - 2*{DC}*t + {CC} = r^2", "correct"),
    ("exercise2.quadratic", f"2t^2 - 4{DC}t + 2{CC} - 2r^2 = 0", "correct"),
    ("exercise2.quadratic", f"t^2 + 2*{DF}*t + {FF} - r^2", "correct"),
    ("exercise2.discriminant", f"4*{DC}^2 - 4*({CC} - r^2)", "correct"),
    ("exercise2.discriminant", f"(2*{DC})^2 - 4*({CC} - r^2)", "correct"),
    ("exercise2.discriminant", f"4*(r^2 - ({CC} - {DC}^2))", "correct"),
    ("exercise2.discriminant", f"4*{DF}^2 - 4*({FF} - r^2)", "correct"),
    ("exercise2.D_squared", f"{CC} - {DC}^2", "correct"),
    ("exercise2.D_squared", f"(c1-{DC}*d1)^2+(c2-{DC}*d2)^2+(c3-{DC}*d3)^2", "correct"),
    ("exercise2.D_squared", f"{FF} - {DF}^2", "correct"),
    ("exercise2.t_near", f"{DC} - sqrt({DC}^2 - {CC} + r^2)", "correct"),
    ("exercise2.t_near", f"{DC} - sqrt(r^2 - ({CC} - {DC}^2))", "correct"),
    ("exercise2.t_near", f"-{DF} - sqrt({DF}^2 - {FF} + r^2)", "correct"),
    ("exercise2.t_near", f"(2{DC} - sqrt(4{DC}^2 - 4{CC} + 4r^2))/2", "correct_unsimplified"),
    ("exercise2.t_far", f"{DC} + sqrt({DC}^2 - {CC} + r^2)", "correct"),
    ("exercise2.t_far", f"{DC} + sqrt(r^2 + {DC}^2 - {CC})", "correct"),
    ("exercise2.t_near", "a - b", "correct"),
    ("exercise2.t_far", "a + sqrt(r^2 - D^2)", "correct"),
    ("exercise2.quadratic", "t^2 - 2a t + c1^2+c2^2+c3^2 - r^2 = 0", "correct"),
    ("exercise2.quadratic", "(t-a)^2 - b^2", "correct"),
    ("exercise2.discriminant", "4(r^2 - D^2)", "correct"),
    ("exercise2.D_squared", f"{CC} - a^2", "correct"),
    (
        "exercise2.t_far",
        r"(d_1 c_1 + d_2 c_2 + d_3 c_3) + \sqrt{(d_1 c_1 + d_2 c_2 + d_3 c_3)^2 - (c_1^2 + c_2^2 + c_3^2) + r^2}",
        "correct",
    ),
]

MISTAKES = [  # (quantity, answer, code)
    ("exercise1.norm_x", "3", "incorrect"),
    ("exercise1.norm_x", "-sqrt(3)", "wrong_sign"),
    ("exercise1.norm_x", "1.732", "approximate"),
    ("exercise1.norm_x", "[sqrt(2), 1, 0]", "wrong_dimension"),
    ("exercise1.norm_y", "3", "incorrect"),
    ("exercise1.norm_y", "1.7", "incorrect"),
    ("exercise1.inner_xy", "1-sqrt(2)", "conjugate"),
    ("exercise1.inner_xy", "-1-sqrt(2)", "wrong_sign"),
    ("exercise1.inner_xy", "2.414", "approximate"),
    ("exercise1.inner_xy", "[sqrt(2), 1, 0]", "wrong_dimension"),
    ("exercise1.cos_angle", "(1-sqrt(2))/3", "conjugate"),
    ("exercise1.cos_angle", "-(1+sqrt(2))/3", "wrong_sign"),
    ("exercise1.cos_angle", "(1+sqrt(2))/sqrt(3)", "incorrect"),
    ("exercise1.cos_angle", "0.8047", "approximate"),
    ("exercise1.cos_angle", "0.80473785412", "approximate"),
    ("exercise1.angle", "acos((1-sqrt(2))/3)", "conjugate"),
    ("exercise1.angle", "(1+sqrt(2))/3", "incorrect"),
    ("exercise1.angle", "0.6355", "approximate"),
    ("exercise1.angle", "36.41", "incorrect"),
    ("exercise1.z", "[-1, sqrt(2), 1-sqrt(2)]", "wrong_sign"),
    ("exercise1.z", f"{Z}/{NORM_Z}", "not_normalized"),
    ("exercise1.z", "[1, -sqrt(2)]", "wrong_dimension"),
    ("exercise1.z", "[[1, -sqrt(2), sqrt(2)-1]]", "wrong_dimension"),
    ("exercise1.z", "1", "wrong_dimension"),
    ("exercise1.z", "[1, sqrt(2), sqrt(2)-1]", "incorrect"),
    ("exercise1.norm_z", "sqrt(6+2*sqrt(2))", "conjugate"),
    ("exercise1.norm_z", "6-2*sqrt(2)", "incorrect"),
    ("exercise1.norm_z", "1.781", "approximate"),
    ("exercise1.z_hat", Z, "not_normalized"),
    ("exercise1.z_hat", f"-{Z}/{NORM_Z}", "wrong_sign"),
    ("exercise1.z_hat", "[0.5615, -0.7941, 0.2326]", "approximate"),
    ("exercise1.z_hat", f"{Z}/(6-2*sqrt(2))", "not_normalized"),
    ("exercise1.u", "[0, 1-sqrt(2), 2]", "not_normalized"),
    ("exercise1.u", f"[0, sqrt(2)-1, -2]/{NORM_Z}", "wrong_sign"),
    ("exercise1.u", f"[1, 1-sqrt(2), 2]/{NORM_Z}", "incorrect"),
    ("exercise1.u", f"[0, 1-sqrt(2)]/{NORM_Z}", "wrong_dimension"),
    ("exercise2.sphere_vector_form", "(x-c1)^2+(y-c2)^2+(z-c3)^2-r", "incorrect"),
    ("exercise2.sphere_vector_form", "(x+c1)^2+(y+c2)^2+(z+c3)^2-r^2", "incorrect"),
    ("exercise2.sphere_vector_form", "r^2-(x-c1)^2-(y-c2)^2-(z-c3)^2", "wrong_sign"),
    ("exercise2.sphere_vector_form", "(x-c1)^2+(y-c2)^2+(z-c3)^2 = r", "incorrect"),
    ("exercise2.sphere_vector_form", "[x-c1, y-c2, z-c3]", "wrong_dimension"),
    ("exercise2.ray_substituted", "(t*d1+c1)^2+(t*d2+c2)^2+(t*d3+c3)^2-r^2", "incorrect"),
    ("exercise2.ray_substituted", "(d1-t*c1)^2+(d2-t*c2)^2+(d3-t*c3)^2-r^2", "incorrect"),
    ("exercise2.quadratic", f"t^2 + 2*{DC}*t + {CC} - r^2", "incorrect"),
    ("exercise2.quadratic", f"t^2 - 2*{DC}*t + {CC} + r^2", "incorrect"),
    ("exercise2.quadratic", f"-t^2 + 2*{DC}*t - {CC} + r^2", "wrong_sign"),
    ("exercise2.quadratic", f"t^2 - 2.0*{DC}*t + {CC} - r^2", "approximate"),
    ("exercise2.quadratic", f"t^2 - 2*{DC}*t + {CC} = 0", "incorrect"),
    ("exercise2.discriminant", f"{DC}^2 - ({CC} - r^2)", "incorrect"),
    ("exercise2.discriminant", f"4*{DC}^2 - 4*({CC} + r^2)", "incorrect"),
    ("exercise2.discriminant", f"-4*{DC}^2 + 4*({CC} - r^2)", "wrong_sign"),
    ("exercise2.discriminant", f"4*{DC}^2 - 4*({CC} - r^2) = 0", "invalid"),
    ("exercise2.D_squared", f"{CC} + {DC}^2", "incorrect"),
    ("exercise2.D_squared", f"{DC}^2 - {CC}", "wrong_sign"),
    ("exercise2.D_squared", f"sqrt({CC} - {DC}^2)", "incorrect"),
    ("exercise2.t_near", f"{DC} + sqrt({DC}^2 - {CC} + r^2)", "conjugate"),
    ("exercise2.t_near", f"-{DC} - sqrt({DC}^2 - {CC} + r^2)", "incorrect"),
    ("exercise2.t_near", f"{DC} - sqrt({DC}^2 - {CC} + r)", "incorrect"),
    ("exercise2.t_near", f"{DC} - {DC}^2 + {CC} - r^2", "incorrect"),
    ("exercise2.t_far", f"{DC} - sqrt({DC}^2 - {CC} + r^2)", "conjugate"),
    ("exercise2.t_far", f"{DC} + sqrt({DC}^2 + {CC} + r^2)", "incorrect"),
    ("exercise2.t_far", f"-{DC} + sqrt({DC}^2 - {CC} + r^2)", "incorrect"),
    ("exercise2.t_near", "a + b", "conjugate"),
    ("exercise2.D_squared", "D^2", "invalid"),  # the quantity itself is not an answer
    ("exercise1.cos_angle", "1/(sqrt(2)-sqrt(2))", "incorrect"),  # undefined
]


@pytest.mark.parametrize("quantity, answer, code", ACCEPTED)
def test_equivalent_forms_are_accepted(quantity, answer, code):
    verdict = check(quantity, answer, limits=GENEROUS)
    assert verdict.correct, (verdict, verdict.method)
    assert verdict.code == code, (verdict, verdict.method)
    assert verdict.exact


@pytest.mark.parametrize("quantity, answer, code", MISTAKES)
def test_common_mistakes_get_their_code(quantity, answer, code):
    verdict = check(quantity, answer, limits=GENEROUS)
    assert not verdict.correct
    assert verdict.code == code, (verdict, verdict.method)
    if "." not in answer and quantity != "exercise1.angle":  # no decimals, no transcendental comparison
        assert verdict.exact, verdict.method


def test_every_named_result_is_in_both_tables():
    for quantity in names():
        assert sum(q == quantity for q, _, _ in ACCEPTED) >= 2, quantity
        assert sum(q == quantity for q, _, _ in MISTAKES) >= 2, quantity


def test_an_answer_without_o_is_judged_at_the_sheet_origin():
    # both the sheet's quadratic (no o) and the general one are right; once o appears, the general one is expected
    assert check("exercise2.quadratic", f"t^2 - 2*{DC}*t + {CC} - r^2").correct
    assert check("exercise2.quadratic", f"t^2 + 2*{DF}*t + {FF} - r^2").correct
    assert not check("exercise2.quadratic", f"t^2 - 2*{DC}*t + {CC} - r^2 + 2*d1*o1*t").correct


def test_unit_direction_is_assumed():
    # t²‖d‖² and t² are the same answer because ‖d‖ = 1 in exercise 2
    verdict = check("exercise2.quadratic", f"t^2*(d1^2+d2^2+d3^2) - 2*{DC}*t + {CC} - r^2")
    assert verdict.correct and "Gröbner" in verdict.method
