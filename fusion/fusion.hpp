// All of the fusion part: include this one header.
#pragma once

#include "fusion/euler_ekf.hpp"
#include "fusion/madgwick.hpp"
#include "fusion/madgwick_fields.hpp"
#include "fusion/mahony.hpp"
#include "fusion/mahony_ekf.hpp"
#include "fusion/mahony_ekf_fields.hpp"
#include "fusion/portable_math.hpp"
#include "fusion/quaternion.hpp"
#include "fusion/robust_gates.hpp"
#include "fusion/scalar.hpp"
#include "fusion/value_ops.hpp"
#include "fusion/vqf.hpp"
#include "fusion/vqf_fields.hpp"
