// SPDX-License-Identifier: BSD-3-Clause
// PLACEHOLDER: to be written (issue 6, D2).
