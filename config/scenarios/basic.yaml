# The paper's basic scenario: ideal plant, the square of eq. (36).
name: basic
description: ideal plant
